// SPDX-License-Identifier: MIT
#include "ltsg/io/model_file.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <tuple>

#include "learn/learn_fixtures.hpp"
#include "ltsg/common/errors.hpp"
#include "ltsg/io/config_files.hpp"
#include "ltsg/learn/network_predictor.hpp"

namespace ltsg::io {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

learn::NetWeights Weights(int f, int h) {
  return testing::RandomNetWeights(f, h, 1, 0.3, 2.0, -0.2);
}

learn::PredictorModel LeoModel() {
  const config::Scenario& sc = testing::ShippedScenario("leo");
  learn::PredictorModel m;
  m.name = "test";
  m.scenario_name = sc.name;
  m.scenario_hash = sc.hash;
  m.dataset_sha256 = "00";
  m.libtorch_version = "none";
  m.period_s = testing::ShippedModel("leo").period_s();
  m.near_distance_km = sc.phases.near_distance_km;
  for (const learn::PhaseSpec& s : sc.phases.phases) {
    learn::PhaseModel p;
    p.spec = s;
    p.hyper.hidden = 6;
    p.label_min_s = -300.0;
    p.label_max_s = 0.0;
    p.weights = Weights(learn::FeatureCount(m.features), 6);
    m.phases.push_back(p);
  }
  return m;
}

class ModelFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("ltsg_model_test_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    WriteModel(LeoModel(), dir_.string(), {{"training.md", "# report\n"}});
  }
  void TearDown() override { fs::remove_all(dir_); }
  json Manifest() const {
    std::ifstream f(dir_ / "model.json");
    return json::parse(f);
  }
  void SetManifest(const json& j) const { std::ofstream(dir_ / "model.json") << j.dump(2); }
  // Expects ReadModel to fail with the model exit code and a message containing each part.
  void ExpectError(const std::vector<std::string>& parts,
                   const config::Scenario* sc = nullptr) const {
    try {
      ReadModel(dir_.string(), sc);
      ADD_FAILURE() << "no error";
    } catch (const InputError& e) {
      EXPECT_EQ(e.code(), ExitCode::kModel) << e.what();
      for (const auto& p : parts)
        EXPECT_NE(std::string(e.what()).find(p), std::string::npos) << e.what();
    }
  }
  fs::path dir_;
};

TEST_F(ModelFileTest, RoundTripsEveryParameterExactly) {
  const learn::PredictorModel in = LeoModel();
  const learn::PredictorModel out = ReadModel(dir_.string(), &testing::ShippedScenario("leo"));
  ASSERT_EQ(out.phases.size(), in.phases.size());
  for (std::size_t i = 0; i < in.phases.size(); ++i) {
    EXPECT_EQ(out.phases[i].weights.weight_ih, in.phases[i].weights.weight_ih);
    EXPECT_EQ(out.phases[i].weights.weight_hh, in.phases[i].weights.weight_hh);
    EXPECT_EQ(out.phases[i].weights.fc_bias, in.phases[i].weights.fc_bias);
    EXPECT_EQ(out.phases[i].label_min_s, in.phases[i].label_min_s);
    EXPECT_EQ(out.phases[i].spec.window, in.phases[i].spec.window);
  }
  EXPECT_TRUE(fs::exists(dir_ / "training.md"));
  // The loaded model runs.
  learn::NetworkPredictor p(out);
  p.Observe(0.0, testing::ShippedModel("leo").ChiefAt(0), testing::NominalDeputy("leo"), -100.0);
  const governor::ShiftPrediction s = p.Predict();
  EXPECT_TRUE(s.available);
  EXPECT_EQ(s.phase, 0);
  EXPECT_GE(s.t_back_s, -300.0);
  EXPECT_LE(s.t_back_s, 0.0);
}

learn::PredictorModel LeoMlpModel() {
  learn::PredictorModel m = LeoModel();
  for (learn::PhaseModel& p : m.phases)
    p.weights =
        testing::RandomMlpWeights(learn::FeatureCount(m.features), 6, p.spec.window, 2, 0.3, 2.0);
  return m;
}

TEST_F(ModelFileTest, TheMlpAblationRoundTripsAndRuns) {
  const learn::PredictorModel in = LeoMlpModel();
  WriteModel(in, dir_.string());
  EXPECT_EQ(Manifest()["phases"][1]["architecture"]["type"], "mlp");
  const learn::PredictorModel out = ReadModel(dir_.string(), &testing::ShippedScenario("leo"));
  for (std::size_t i = 0; i < in.phases.size(); ++i) {
    const learn::NetWeights& a = in.phases[i].weights;
    const learn::NetWeights& b = out.phases[i].weights;
    EXPECT_EQ(b.architecture, learn::Architecture::kMlp);
    EXPECT_EQ(b.window, a.window);
    EXPECT_EQ(b.l1_weight, a.l1_weight);
    EXPECT_EQ(b.l1_bias, a.l1_bias);
    EXPECT_EQ(b.l2_weight, a.l2_weight);
    EXPECT_EQ(b.l2_bias, a.l2_bias);
    EXPECT_EQ(b.fc_weight, a.fc_weight);
  }
  learn::NetworkPredictor p(out);
  const State chief = testing::ShippedModel("leo").ChiefAt(0);
  const State deputy = testing::NominalDeputy("leo");
  for (int k = 0; k < 3; ++k) p.Observe(k, chief, deputy, -100.0);
  const governor::ShiftPrediction s = p.Predict();  // far phase, w = 2
  EXPECT_TRUE(s.available);
  EXPECT_EQ(s.phase, 1);
  EXPECT_TRUE(std::isfinite(s.t_back_s));
}

TEST_F(ModelFileTest, AnArchitectureTheWeightsFileDoesNotHoldIsRejected) {
  const fs::path tmp = dir_.string() + ".mlp";
  WriteModel(LeoMlpModel(), tmp.string());
  json o = json::parse(std::ifstream(tmp / "model.json"));
  fs::copy_file(tmp / "far.h5", dir_ / "far.h5", fs::copy_options::overwrite_existing);
  fs::remove_all(tmp);
  json j = Manifest();
  j["phases"][1]["weights_sha256"] = o["phases"][1]["weights_sha256"];
  SetManifest(j);
  ExpectError({"far.h5", "attribute architecture", "expected lstm", "got mlp"});
  j["phases"][1]["architecture"]["type"] = "transformer";
  SetManifest(j);
  ExpectError({"phases[1].architecture.type", "transformer"});
}

TEST_F(ModelFileTest, RewritingReplacesTheDirectoryAtomically) {
  learn::PredictorModel m = LeoModel();
  m.name = "second";
  WriteModel(m, dir_.string());
  EXPECT_EQ(ReadModel(dir_.string()).name, "second");
  EXPECT_FALSE(fs::exists(dir_ / "training.md"));  // the old directory is gone, not merged
  // This write's temporary, not those of tests running beside it in other processes.
  const std::string tmp = "." + dir_.filename().string() + ".tmp.";
  for (const auto& e : fs::directory_iterator(dir_.parent_path()))
    EXPECT_NE(e.path().filename().string().rfind(tmp, 0), 0u) << e.path();
}

TEST_F(ModelFileTest, TruncatedWeightsAreRejected) {
  const fs::path w = dir_ / "far.h5";
  fs::resize_file(w, fs::file_size(w) / 2);
  ExpectError({"far.h5", "SHA-256"});
}

TEST_F(ModelFileTest, RandomBytesAreRejected) {
  std::ofstream(dir_ / "model.json") << "\x89\x01garbage{";
  ExpectError({"model.json", "not valid JSON"});
}

TEST_F(ModelFileTest, ForeignWeightsWithAMatchingChecksumStillFailOnShapes) {
  // Replace far.h5 by near.h5's twin of another size and fix the checksum: the shape check
  // must catch what LibTorch would silently load.
  learn::PredictorModel other = LeoModel();
  for (auto& p : other.phases) {
    p.hyper.hidden = 5;
    p.weights = Weights(9, 5);
  }
  const fs::path tmp = dir_.string() + ".other";
  WriteModel(other, tmp.string());
  fs::copy_file(tmp / "far.h5", dir_ / "far.h5", fs::copy_options::overwrite_existing);
  json j = Manifest();
  json o = json::parse(std::ifstream(tmp / "model.json"));
  j["phases"][1]["weights_sha256"] = o["phases"][1]["weights_sha256"];
  SetManifest(j);
  fs::remove_all(tmp);
  ExpectError({"far.h5", "hidden", "expected 6", "got 5"});
}

TEST_F(ModelFileTest, WrongArchitectureIsRejected) {
  json j = Manifest();
  j["phases"][0]["architecture"]["features"] = 12;
  SetManifest(j);
  ExpectError({"phases[0].architecture.features", "expected 9"});
}

TEST_F(ModelFileTest, MissingNormalizationIsRejected) {
  json j = Manifest();
  j["phases"][2].erase("normalization");
  SetManifest(j);
  ExpectError({"phases[2].normalization", "missing"});
}

TEST_F(ModelFileTest, NewerSchemaIsRejected) {
  json j = Manifest();
  j["schema_version"] = 99;
  SetManifest(j);
  ExpectError({"schema_version", "newer"});
}

TEST_F(ModelFileTest, AModelOfAnotherScenarioIsRejected) {
  ExpectError({"scenario_hash", "molniya"}, &testing::ShippedScenario("molniya"));
}

TEST_F(ModelFileTest, AModelWithOtherWindowsThanTheScenarioIsRejected) {
  const config::Scenario sc =
      LoadScenario(testing::SourcePath("scenarios/leo.toml"), {"learning.window_near=4"});
  ExpectError({"phases.near.window", "window_near = 4"}, &sc);
}

TEST_F(ModelFileTest, RawEciFeaturesRefuseSinglePrecisionInference) {
  const config::Scenario single = LoadScenario(testing::SourcePath("scenarios/leo.toml"),
                                               {"learning.inference_precision=single"});
  EXPECT_NO_THROW(ReadModel(dir_.string(), &single));  // physics features: fine
  learn::PredictorModel raw = LeoModel();
  raw.features = learn::FeatureSet::kRawEci;
  for (learn::PhaseModel& p : raw.phases) p.weights = Weights(learn::FeatureCount(raw.features), 6);
  WriteModel(raw, dir_.string());
  EXPECT_NO_THROW(ReadModel(dir_.string(), &testing::ShippedScenario("leo")));
  ExpectError({"features", "raw_eci", "inference_precision", "float32"}, &single);
}

TEST_F(ModelFileTest, HybridParametersDoNotChangeTheScenarioHash) {
  const config::Scenario sc =
      LoadScenario(testing::SourcePath("scenarios/leo.toml"), {"learning.hybrid_n1=9"});
  EXPECT_EQ(sc.hash, testing::ShippedScenario("leo").hash);
  EXPECT_NE(sc.resolved_toml, testing::ShippedScenario("leo").resolved_toml);
  EXPECT_NO_THROW(ReadModel(dir_.string(), &sc));
}

TEST_F(ModelFileTest, TheVerificationProcedureDoesNotChangeTheScenarioHash) {
  // Full and certified verification give the same labels (docs/certificate.md), so one model serves
  // both.
  const config::Scenario sc =
      LoadScenario(testing::SourcePath("scenarios/leo.toml"),
                   {"governor.verification=full", "governor.certificate_check_every_steps=1",
                    "governor.certificate_max_shift_s=10.0"});
  EXPECT_EQ(sc.hash, testing::ShippedScenario("leo").hash);
  EXPECT_NO_THROW(ReadModel(dir_.string(), &sc));
  EXPECT_NO_THROW(ReadModel(testing::SourcePath("models/leo"), &sc));
  // Any key that changes a verdict still does.
  const config::Scenario other =
      LoadScenario(testing::SourcePath("scenarios/leo.toml"), {"governor.tolerance_s=1e-4"});
  EXPECT_NE(other.hash, sc.hash);
}

TEST_F(ModelFileTest, WrongTypesAnywhereAreModelErrorsNotCrashes) {
  // Shapes the fuzz target explores: nlohmann's get<> of a wrong type throws its own exception,
  // which must never escape as anything but an InputError.
  for (const char* patch : {R"({"feature_names": [1, 2]})", R"({"phases": [{"metrics": "x"}]})",
                            R"({"phases": 3})", R"({"seed": -1})", R"({"period_s": "1"})"}) {
    json j = Manifest();
    j.merge_patch(json::parse(patch));
    try {
      ParseModelManifest(j.dump(), "model.json");
      ADD_FAILURE() << "accepted " << patch;
    } catch (const InputError& e) {
      EXPECT_EQ(e.code(), ExitCode::kModel);
    }
  }
  // Metrics are informative: a wrongly typed one is ignored, not fatal.
  json j = Manifest();
  j["phases"][0]["metrics"]["test_mae_s"] = "fast";
  EXPECT_EQ(ParseModelManifest(j.dump(), "model.json").phases[0].metrics.test_mae_s, 0.0);
}

TEST(ModelFile, MissingDirectoryIsAModelError) {
  try {
    ReadModel("/nonexistent/model");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.code(), ExitCode::kModel);
    EXPECT_NE(std::string(e.what()).find("/nonexistent/model"), std::string::npos);
  }
}

}  // namespace
}  // namespace ltsg::io

namespace ltsg::io {
namespace {

// The committed models load against their scenarios, every check included.
TEST(ShippedModels, LoadAgainstTheirScenarios) {
  for (const auto& [dir, scenario, arch] :
       {std::tuple{"leo", "leo", learn::Architecture::kLstm},
        std::tuple{"molniya", "molniya", learn::Architecture::kLstm},
        std::tuple{"molniya-mlp", "molniya", learn::Architecture::kMlp}}) {
    const learn::PredictorModel m = ReadModel(testing::SourcePath(std::string("models/") + dir),
                                              &testing::ShippedScenario(scenario));
    for (const learn::PhaseModel& p : m.phases) {
      EXPECT_EQ(p.weights.architecture, arch) << dir;
      EXPECT_GT(p.metrics.test_windows, 0) << dir;
    }
    // It predicts a shift in [-P, 0] once its longest window is full.
    learn::NetworkPredictor pred(m);
    const governor::ClosedLoopModel& model = testing::ShippedModel(scenario);
    const State deputy = testing::NominalDeputy(scenario);
    for (int k = 0; k < m.max_window(); ++k)
      pred.Observe(10.0 * k, model.ChiefAt(10 * k), deputy, -1.0);
    const governor::ShiftPrediction s = pred.Predict();
    ASSERT_TRUE(s.available) << dir;
    EXPECT_LE(s.t_back_s, 0.0 + 1e-9) << dir;
    EXPECT_GE(s.t_back_s, -model.period_s()) << dir;
  }
}

}  // namespace
}  // namespace ltsg::io
