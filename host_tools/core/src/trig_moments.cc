// MATLAB gSin.m / gTrig.m. Every output is e sin(x_i + q pi/2); for two outputs j, l on inputs
// i, k with lambda = -(v_ii + v_kk)/2:
//   cov = e_j e_l / 2 [ (e^{lambda + v_ik} - e^lambda) cos(m_i - m_k + (q_j - q_l) pi/2)
//                     - (e^{lambda - v_ik} - e^lambda) cos(m_i + m_k + (q_j + q_l) pi/2) ].
// Quarter turns are applied exactly (sign and sin/cos swap), never as x + pi/2.
#include "safepilco/core/trig_moments.h"

#include <cmath>
#include <stdexcept>

namespace safepilco::core {

namespace {

double sin_quarter(double x, int q) {
  switch (((q % 4) + 4) % 4) {
    case 0: return std::sin(x);
    case 1: return std::cos(x);
    case 2: return -std::sin(x);
    default: return -std::cos(x);
  }
}
double cos_quarter(double x, int q) { return sin_quarter(x, q + 1); }

struct PairTerms {
  double h, e0, e1, e2, cm, cp, sm, sp;
};

PairTerms pair_terms(const Eigen::VectorXd& m, const Eigen::MatrixXd& v, const TrigTerm& tj, const TrigTerm& tl) {
  const Eigen::Index i = tj.index, k = tl.index;
  const double lambda = -0.5 * (v(i, i) + v(k, k));
  PairTerms p;
  p.h = 0.5 * tj.amplitude * tl.amplitude;
  p.e0 = std::exp(lambda);
  p.e1 = std::exp(lambda + v(i, k));
  p.e2 = std::exp(lambda - v(i, k));
  p.cm = cos_quarter(m(i) - m(k), tj.quarter_turns - tl.quarter_turns);
  p.cp = cos_quarter(m(i) + m(k), tj.quarter_turns + tl.quarter_turns);
  p.sm = sin_quarter(m(i) - m(k), tj.quarter_turns - tl.quarter_turns);
  p.sp = sin_quarter(m(i) + m(k), tj.quarter_turns + tl.quarter_turns);
  return p;
}

void check(const Eigen::VectorXd& m, const Eigen::MatrixXd& v, const std::vector<TrigTerm>& terms) {
  if (v.rows() != m.size() || v.cols() != m.size()) {
    throw std::invalid_argument("trig_moments: covariance must be d x d for a mean of size d");
  }
  for (const TrigTerm& t : terms) {
    if (t.index < 0 || t.index >= m.size()) throw std::invalid_argument("trig_moments: index out of range");
  }
}

}  // namespace

std::vector<TrigTerm> gsin_terms(const std::vector<Eigen::Index>& indices, const Eigen::VectorXd& amplitudes) {
  if (static_cast<Eigen::Index>(indices.size()) != amplitudes.size()) {
    throw std::invalid_argument("gsin_terms: one amplitude per index");
  }
  std::vector<TrigTerm> terms;
  for (size_t j = 0; j < indices.size(); ++j) {
    terms.push_back({indices[j], amplitudes(static_cast<Eigen::Index>(j)), 0});
  }
  return terms;
}

std::vector<TrigTerm> gtrig_terms(const std::vector<Eigen::Index>& indices, const Eigen::VectorXd& amplitudes) {
  std::vector<TrigTerm> terms;
  for (const TrigTerm& t : gsin_terms(indices, amplitudes)) {
    terms.push_back({t.index, t.amplitude, 0});
    terms.push_back({t.index, t.amplitude, 1});
  }
  return terms;
}

TrigMoments trig_moments(const Eigen::VectorXd& m, const Eigen::MatrixXd& v, const std::vector<TrigTerm>& terms) {
  check(m, v, terms);
  const Eigen::Index k = static_cast<Eigen::Index>(terms.size());
  TrigMoments out;
  out.M.resize(k);
  out.S.resize(k, k);
  out.C = Eigen::MatrixXd::Zero(m.size(), k);
  for (Eigen::Index j = 0; j < k; ++j) {
    const TrigTerm& t = terms[static_cast<size_t>(j)];
    const double damp = t.amplitude * std::exp(-0.5 * v(t.index, t.index));
    out.M(j) = damp * sin_quarter(m(t.index), t.quarter_turns);
    out.C(t.index, j) = damp * cos_quarter(m(t.index), t.quarter_turns);
    for (Eigen::Index l = 0; l <= j; ++l) {
      const PairTerms p = pair_terms(m, v, t, terms[static_cast<size_t>(l)]);
      out.S(j, l) = p.h * ((p.e1 - p.e0) * p.cm - (p.e2 - p.e0) * p.cp);
      out.S(l, j) = out.S(j, l);
    }
  }
  return out;
}

void trig_moments_backward(const Eigen::VectorXd& m, const Eigen::MatrixXd& v, const std::vector<TrigTerm>& terms,
                           const Eigen::VectorXd& dM, const Eigen::MatrixXd& dS, const Eigen::MatrixXd& dC,
                           Eigen::Ref<Eigen::VectorXd> dm, Eigen::Ref<Eigen::MatrixXd> dv) {
  check(m, v, terms);
  const Eigen::Index k = static_cast<Eigen::Index>(terms.size());
  Eigen::MatrixXd dvl = Eigen::MatrixXd::Zero(v.rows(), v.cols());
  for (Eigen::Index j = 0; j < k; ++j) {
    const TrigTerm& t = terms[static_cast<size_t>(j)];
    const Eigen::Index i = t.index;
    const double damp = t.amplitude * std::exp(-0.5 * v(i, i));
    const double sn = sin_quarter(m(i), t.quarter_turns), cs = cos_quarter(m(i), t.quarter_turns);
    if (dM.size() != 0) {
      dm(i) += dM(j) * damp * cs;
      dvl(i, i) -= 0.5 * dM(j) * damp * sn;
    }
    if (dC.size() != 0) {
      dm(i) -= dC(i, j) * damp * sn;
      dvl(i, i) -= 0.5 * dC(i, j) * damp * cs;
    }
    if (dS.size() == 0) continue;
    for (Eigen::Index l = 0; l < k; ++l) {
      const double w = dS(j, l);
      if (w == 0.0) continue;
      const TrigTerm& tl = terms[static_cast<size_t>(l)];
      const Eigen::Index kk = tl.index;
      const PairTerms p = pair_terms(m, v, t, tl);
      const double d1 = p.e1 - p.e0, d2 = p.e2 - p.e0;
      const double dlambda = w * p.h * (d1 * p.cm - d2 * p.cp);
      dvl(i, i) -= 0.5 * dlambda;
      dvl(kk, kk) -= 0.5 * dlambda;
      dvl(i, kk) += w * p.h * (p.e1 * p.cm + p.e2 * p.cp);
      dm(i) += w * p.h * (-d1 * p.sm + d2 * p.sp);
      dm(kk) += w * p.h * (d1 * p.sm + d2 * p.sp);
    }
  }
  dv += 0.5 * (dvl + dvl.transpose());
}

}  // namespace safepilco::core
