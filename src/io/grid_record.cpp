// SPDX-License-Identifier: MIT
#include "ltsg/io/grid_record.hpp"

#include <fmt/format.h>

#include <nlohmann/json.hpp>

#include "io/json_read.hpp"
#include "ltsg/common/errors.hpp"
#include "ltsg/io/files.hpp"

namespace ltsg::io {

namespace {

nlohmann::ordered_json HyperJson(const learn::HyperParams& h) {
  return {{"hidden", h.hidden},
          {"dropout", h.dropout},
          {"batch", h.batch},
          {"learning_rate", h.learning_rate},
          {"eta", h.eta}};
}

}  // namespace

std::string GridRecordJson(const GridRecord& r) {
  const nlohmann::ordered_json j{{"phase", r.phase},
                                 {"window", r.window},
                                 {"setup", r.setup},
                                 {"config", r.config},
                                 {"hyperparameters", HyperJson(r.hyper)},
                                 {"folds", r.folds},
                                 {"mean_validation_loss", r.mean_validation_loss},
                                 {"fold_validation_loss", r.fold_validation_loss},
                                 {"fold_best_epoch", r.fold_best_epoch}};
  return j.dump(2) + "\n";
}

GridRecord ReadGridRecord(const std::string& path,
                          const std::string& setup,
                          int window,
                          const learn::HyperParams& hyper,
                          std::size_t config,
                          const std::string& grid_path,
                          const std::string& work_grid_dir) {
  using json = nlohmann::ordered_json;
  const json j = internal::ParseJson(ReadTextFile(path), path);
  const std::size_t w = static_cast<std::size_t>(window);
  if (!j.is_object() || !j.contains("setup") || j["setup"] != setup || !j.contains("window") ||
      j["window"] != w)
    throw InputError(
        path, "setup",
        fmt::format("grid record of another search ({}), this one is {} "
                    "window={}: use another --out or delete {}",
                    j.is_object() && j.contains("setup") ? j["setup"].dump() : "no setup recorded",
                    setup, w, work_grid_dir));
  if (!j.contains("hyperparameters") || j["hyperparameters"] != HyperJson(hyper))
    throw InputError(
        path, "hyperparameters",
        fmt::format("differ from configuration {} of {}: the grid changed", config, grid_path));
  GridRecord r;
  r.setup = setup;
  r.window = window;
  r.hyper = hyper;
  r.config = config;
  if (!j.contains("mean_validation_loss") || !j["mean_validation_loss"].is_number())
    throw InputError(path, "mean_validation_loss", "expected a number");
  r.mean_validation_loss = j["mean_validation_loss"].get<double>();
  r.phase = j.value("phase", std::string());
  return r;
}

}  // namespace ltsg::io
