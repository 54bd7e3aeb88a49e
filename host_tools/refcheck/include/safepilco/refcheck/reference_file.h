// Reading the Octave reference vectors (../shared/docs/reference-vectors.md section 2):
// {"meta", "shapes", "data"}, every numeric leaf of data with its MATLAB size() in shapes.
#ifndef SAFEPILCO_REFCHECK_REFERENCE_FILE_H_
#define SAFEPILCO_REFCHECK_REFERENCE_FILE_H_

#include <Eigen/Dense>
#include <memory>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

namespace safepilco::refcheck {

// Unreadable file, malformed JSON, a missing field or a shape that does not fit its data.
class ReferenceError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A node of data together with its shapes twin; path names it in error messages.
class RefNode {
 public:
  RefNode(const nlohmann::json* data, const nlohmann::json* shapes, std::string path);

  bool has(const std::string& key) const;
  RefNode operator[](const std::string& key) const;  // throws ReferenceError when missing
  RefNode at(size_t i) const;                        // element of a JSON array (losssat cases)
  size_t array_size() const;
  const std::string& path() const { return path_; }

  Eigen::MatrixXd matrix() const;               // scalar, vector or 2-D leaf
  std::vector<Eigen::MatrixXd> slices() const;  // 3-D leaf A(:,:,k), one matrix per k
  Eigen::VectorXd vector() const;               // any N x 1 or 1 x N leaf as a column
  double scalar() const;
  std::vector<Eigen::Index> indices() const;  // 1-based MATLAB indices -> 0-based

 private:
  std::vector<Eigen::Index> shape() const;
  const nlohmann::json* data_;
  const nlohmann::json* shapes_;
  std::string path_;
};

class ReferenceFile {
 public:
  static ReferenceFile load(const std::string& filename);  // throws ReferenceError
  RefNode data() const;
  const nlohmann::json& meta() const { return root_->at("meta"); }
  bool has_data() const;
  const nlohmann::json& json() const { return *root_; }

 private:
  std::shared_ptr<nlohmann::json> root_;
};

}  // namespace safepilco::refcheck

#endif  // SAFEPILCO_REFCHECK_REFERENCE_FILE_H_
