#include "safepilco/core/jacobian.h"

namespace safepilco::core {

BlockJacobians block_jacobians(const std::vector<std::pair<Eigen::Index, Eigen::Index>>& shapes, const BlockVjp& vjp) {
  std::vector<Eigen::MatrixXd> adj;
  for (const auto& [r, c] : shapes) adj.push_back(Eigen::MatrixXd::Zero(r, c));
  BlockJacobians J;
  for (size_t k = 0; k < shapes.size(); ++k) {
    const Eigen::Index rows = adj[k].size();
    if (rows == 0) {
      J.dm.emplace_back();
      J.ds.emplace_back();
      J.dp.emplace_back();
    }
    for (Eigen::Index r = 0; r < rows; ++r) {
      adj[k](r) = 1.0;
      const BlockGradient g = vjp(adj);
      adj[k](r) = 0.0;
      if (r == 0) {
        J.dm.emplace_back(rows, g.dm.size());
        J.ds.emplace_back(rows, g.ds.size());
        J.dp.emplace_back(rows, g.dp.size());
      }
      J.dm[k].row(r) = g.dm.transpose();
      J.ds[k].row(r) = g.ds.reshaped().transpose();
      J.dp[k].row(r) = g.dp.transpose();
    }
  }
  return J;
}

}  // namespace safepilco::core
