// Loads matrices from the Octave reference files (../shared/reference/octave, layout in
// ../shared/docs/reference-vectors.md section 2): `shapes` gives each leaf's MATLAB size.
#ifndef SAFEPILCO_TESTS_GP_REFERENCE_DATA_H_
#define SAFEPILCO_TESTS_GP_REFERENCE_DATA_H_

#include <Eigen/Dense>
#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

namespace safepilco::gp::testing {

class ReferenceFile {
 public:
  explicit ReferenceFile(const std::string& name) {
    const std::string path = std::string(SAFEPILCO_REFERENCE_DIR) + "/" + name;
    std::ifstream in(path);
    if (!in) throw std::runtime_error("cannot open reference file " + path);
    json_ = nlohmann::json::parse(in);
  }

  // "gp1/M" style paths into data and shapes.
  Eigen::MatrixXd matrix(const std::string& path) const {
    const nlohmann::json& value = at(json_.at("data"), path);
    const nlohmann::json& shape = at(json_.at("shapes"), path);
    const auto rows = shape.at(0).get<Eigen::Index>();
    const auto cols = shape.at(1).get<Eigen::Index>();
    Eigen::MatrixXd m(rows, cols);
    if (value.is_number()) {
      m(0, 0) = value.get<double>();
    } else if (rows == 1 || cols == 1) {
      for (Eigen::Index i = 0; i < rows * cols; ++i) m(i) = value.at(static_cast<std::size_t>(i)).get<double>();
    } else {
      for (Eigen::Index i = 0; i < rows; ++i) {
        for (Eigen::Index j = 0; j < cols; ++j) {
          m(i, j) = value.at(static_cast<std::size_t>(i)).at(static_cast<std::size_t>(j)).get<double>();
        }
      }
    }
    return m;
  }

  double scalar(const std::string& path) const { return matrix(path)(0, 0); }

 private:
  static const nlohmann::json& at(const nlohmann::json& root, const std::string& path) {
    const nlohmann::json* node = &root;
    std::size_t begin = 0;
    while (begin <= path.size()) {
      const std::size_t end = std::min(path.find('/', begin), path.size());
      node = &node->at(path.substr(begin, end - begin));
      begin = end + 1;
    }
    return *node;
  }

  nlohmann::json json_;
};

// max |a - b| / max(|b|, floor): relative error with an absolute floor for tiny entries.
inline double max_relative_error(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, double floor = 1e-12) {
  if (a.rows() != b.rows() || a.cols() != b.cols()) return std::numeric_limits<double>::infinity();
  return ((a - b).array().abs() / b.array().abs().max(floor)).maxCoeff();
}

}  // namespace safepilco::gp::testing

#endif  // SAFEPILCO_TESTS_GP_REFERENCE_DATA_H_
