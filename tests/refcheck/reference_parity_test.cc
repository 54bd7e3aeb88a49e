// Every file of ../shared/reference/octave recomputed by the core and GP code: values and
// derivatives within 1e-9 (1e-7 for the ill-conditioned trainedhyp file), normwise per quantity.
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <filesystem>

#include "safepilco/refcheck/refcheck.h"

namespace safepilco::refcheck {
namespace {

std::vector<std::string> reference_files() {
  std::vector<std::string> files;
  std::error_code ec;
  if (!std::filesystem::is_directory(SAFEPILCO_REFERENCE_DIR, ec)) return files;
  for (const auto& e : std::filesystem::directory_iterator(SAFEPILCO_REFERENCE_DIR)) {
    if (e.path().extension() == ".json") files.push_back(e.path().filename().string());
  }
  std::sort(files.begin(), files.end());
  return files;
}

class ReferenceParity : public ::testing::TestWithParam<std::string> {};
GTEST_ALLOW_UNINSTANTIATED_PARAMETERIZED_TEST(ReferenceParity);  // reported by CoversTheDocumentedFiles

TEST_P(ReferenceParity, EveryQuantityWithinTolerance) {
  const std::string path = std::string(SAFEPILCO_REFERENCE_DIR) + "/" + GetParam();
  const FileReport r = check_reference_file(path);
  if (r.layout == "timings") GTEST_SKIP() << r.note;
  EXPECT_FALSE(r.quantities.empty());
  for (const QuantityResult& q : r.quantities) {
    EXPECT_TRUE(q.ok()) << GetParam() << " " << q.quantity << ": " << (q.error.empty() ? "" : q.error)
                        << " max_rel_err " << q.max_rel_err << " tol " << q.tolerance;
  }
}

INSTANTIATE_TEST_SUITE_P(OctaveFiles, ReferenceParity, ::testing::ValuesIn(reference_files()),
                         [](const ::testing::TestParamInfo<std::string>& info) {
                           std::string n = info.param.substr(0, info.param.size() - 5);
                           for (char& c : n) {
                             if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                           }
                           return n;
                         });

TEST(ReferenceParity, CoversTheDocumentedFiles) {
  const std::vector<std::string> files = reference_files();
  ASSERT_FALSE(files.empty()) << "no reference vectors in " << SAFEPILCO_REFERENCE_DIR
                              << " (configure with -DSAFEPILCO_CORE_REFERENCE_DIR=...)";
  for (const char* f : {"gp_D3_E2_n20.json", "gp_D5_E4_n50.json", "controller_rbf.json", "controller_lin.json",
                        "gtrig_gsin.json", "losssat.json", "propagate_cartpole_rbf_fixedhyp.json",
                        "propagate_cartpole_rbf_trainedhyp.json", "propagate_linear_nodiff3.json",
                        "bench_D10_E8_n300_H15.json", "gp1_D4_E3_n60_M15.json", "train_D3_E2_n30.json"}) {
    EXPECT_NE(std::find(files.begin(), files.end(), f), files.end()) << f;
  }
}

TEST(ReferenceParity, TrainedHypFileGetsTheLooserTolerance) {
  EXPECT_EQ(default_tolerance("x/propagate_cartpole_rbf_trainedhyp.json"), 1e-7);
  EXPECT_EQ(default_tolerance("x/gp_D3_E2_n20.json"), 1e-9);
}

TEST(ReferenceParity, BadFilesAreClearErrors) {
  EXPECT_THROW(check_reference_file("/nonexistent/file.json"), ReferenceError);
}

}  // namespace
}  // namespace safepilco::refcheck
