#include "safepilco/refcheck/reference_file.h"

#include <cmath>
#include <fstream>
#include <sstream>

namespace safepilco::refcheck {

using nlohmann::json;

RefNode::RefNode(const json* data, const json* shapes, std::string path)
    : data_(data), shapes_(shapes), path_(std::move(path)) {}

bool RefNode::has(const std::string& key) const { return data_->is_object() && data_->contains(key); }

RefNode RefNode::operator[](const std::string& key) const {
  const std::string p = path_.empty() ? key : path_ + "." + key;
  if (!has(key)) throw ReferenceError("missing field '" + p + "'");
  if (!shapes_ || !shapes_->is_object() || !shapes_->contains(key)) {
    throw ReferenceError("no shapes entry for '" + p + "'");
  }
  return RefNode(&data_->at(key), &shapes_->at(key), p);
}

RefNode RefNode::at(size_t i) const {
  const std::string p = path_ + "[" + std::to_string(i) + "]";
  if (!data_->is_array() || i >= data_->size()) throw ReferenceError("missing element '" + p + "'");
  if (!shapes_ || !shapes_->is_array() || i >= shapes_->size()) {
    throw ReferenceError("no shapes entry for '" + p + "'");
  }
  return RefNode(&data_->at(i), &shapes_->at(i), p);
}

size_t RefNode::array_size() const { return data_->is_array() ? data_->size() : 0; }

std::vector<Eigen::Index> RefNode::shape() const {
  if (!shapes_->is_array() || shapes_->empty()) throw ReferenceError("bad shape for '" + path_ + "'");
  std::vector<Eigen::Index> s;
  for (const json& v : *shapes_) {
    if (!v.is_number_integer() || v.get<long long>() < 0) {
      throw ReferenceError("bad shape for '" + path_ + "'");
    }
    s.push_back(v.get<Eigen::Index>());
  }
  return s;
}

namespace {

double number(const json& v, const std::string& path) {
  if (!v.is_number()) throw ReferenceError("non-numeric value in '" + path + "'");
  return v.get<double>();
}

}  // namespace

Eigen::MatrixXd RefNode::matrix() const {
  const std::vector<Eigen::Index> s = shape();
  if (s.size() != 2) throw ReferenceError("'" + path_ + "' is not a 2-D array");
  const Eigen::Index r = s[0], c = s[1];
  Eigen::MatrixXd m(r, c);
  if (r * c == 0) {
    if (!data_->is_array() || !data_->empty()) throw ReferenceError("'" + path_ + "': data does not fit shape");
    return m;
  }
  if (r * c == 1) {
    const json& v = data_->is_array() && data_->size() == 1 ? data_->at(0) : *data_;
    m(0, 0) = number(v, path_);
    return m;
  }
  if (!data_->is_array()) throw ReferenceError("'" + path_ + "': data does not fit shape");
  if (r == 1 || c == 1) {
    if (static_cast<Eigen::Index>(data_->size()) != r * c) {
      throw ReferenceError("'" + path_ + "': data does not fit shape");
    }
    for (Eigen::Index i = 0; i < r * c; ++i) m(i) = number(data_->at(static_cast<size_t>(i)), path_);
    return m;
  }
  if (static_cast<Eigen::Index>(data_->size()) != r) throw ReferenceError("'" + path_ + "': data does not fit shape");
  for (Eigen::Index i = 0; i < r; ++i) {
    const json& row = data_->at(static_cast<size_t>(i));
    if (!row.is_array() || static_cast<Eigen::Index>(row.size()) != c) {
      throw ReferenceError("'" + path_ + "': data does not fit shape");
    }
    for (Eigen::Index j = 0; j < c; ++j) m(i, j) = number(row.at(static_cast<size_t>(j)), path_);
  }
  return m;
}

std::vector<Eigen::MatrixXd> RefNode::slices() const {
  const std::vector<Eigen::Index> s = shape();
  if (s.size() != 3) throw ReferenceError("'" + path_ + "' is not a 3-D array");
  if (!data_->is_array() || static_cast<Eigen::Index>(data_->size()) != s[2]) {
    throw ReferenceError("'" + path_ + "': data does not fit shape");
  }
  json slice_shape = json::array({s[0], s[1]});
  std::vector<Eigen::MatrixXd> out;
  for (size_t k = 0; k < data_->size(); ++k) {
    out.push_back(RefNode(&data_->at(k), &slice_shape, path_ + "(:,:," + std::to_string(k + 1) + ")").matrix());
  }
  return out;
}

Eigen::VectorXd RefNode::vector() const {
  const Eigen::MatrixXd m = matrix();
  if (m.rows() != 1 && m.cols() != 1 && m.size() != 0) throw ReferenceError("'" + path_ + "' is not a vector");
  return m.reshaped();
}

double RefNode::scalar() const {
  const Eigen::MatrixXd m = matrix();
  if (m.size() != 1) throw ReferenceError("'" + path_ + "' is not a scalar");
  return m(0, 0);
}

std::vector<Eigen::Index> RefNode::indices() const {
  const Eigen::VectorXd v = vector();
  std::vector<Eigen::Index> out;
  for (Eigen::Index i = 0; i < v.size(); ++i) {
    const double x = v(i);
    if (x < 1.0 || x != std::floor(x)) throw ReferenceError("'" + path_ + "': not a 1-based index");
    out.push_back(static_cast<Eigen::Index>(x) - 1);
  }
  return out;
}

ReferenceFile ReferenceFile::load(const std::string& filename) {
  std::ifstream in(filename);
  if (!in) throw ReferenceError(filename + ": cannot open file");
  std::stringstream buf;
  buf << in.rdbuf();
  ReferenceFile f;
  f.root_ = std::make_shared<nlohmann::json>();
  try {
    *f.root_ = json::parse(buf.str());
  } catch (const json::parse_error& e) {
    throw ReferenceError(filename + ": malformed JSON: " + e.what());
  }
  if (!f.root_->is_object() || !f.root_->contains("meta")) {
    throw ReferenceError(filename + ": not a reference file (no top-level \"meta\")");
  }
  return f;
}

bool ReferenceFile::has_data() const {
  return root_->contains("data") && root_->contains("shapes") && root_->at("data").is_object();
}

RefNode ReferenceFile::data() const {
  if (!has_data()) throw ReferenceError("no \"data\"/\"shapes\" objects");
  return RefNode(&root_->at("data"), &root_->at("shapes"), "");
}

}  // namespace safepilco::refcheck
