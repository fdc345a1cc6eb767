// SPDX-License-Identifier: MIT
// The `ltsg._core` extension (docs/python.md): binds the run layer (run/simulate.hpp,
// run/campaign.hpp, run/governor_factory.hpp) and the readers of io, one concept per
// bind_*.cpp. The pure-Python package beside it (python/ltsg/) gives the documented API; names
// here are its building blocks.
#include "core.hpp"

PYBIND11_MODULE(_core, m) {
  using namespace ltsg;
  using namespace ltsg::python;
  m.doc() = "ltsg C++ core (use the ltsg package, docs/python.md)";
  m.attr("version") = kVersion;
  m.attr("git_commit") = GitCommit();
  m.attr("source_dir") = LTSG_SOURCE_DIR;  // ltsg.data's last resort: the tree it was built from
  py::register_exception_translator(&TranslateErrors);
  BindScenario(m);
  BindMission(m);
  BindCampaign(m);
  BindGovernor(m);
  BindReaders(m);
  BindFrames(m);
}
