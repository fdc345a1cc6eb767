# Two programs (README, "Programs"): ltsg, every subcommand but training, without LibTorch; and
# ltsg-train, which `ltsg train` runs, the only program that links LibTorch.
find_package(MPI COMPONENTS CXX QUIET)
find_package(Threads REQUIRED)

add_library(ltsg_cli_common STATIC program.cpp)
target_link_libraries(ltsg_cli_common PUBLIC ltsg::common CLI11::CLI11 fmt::fmt Threads::Threads)
if(MPI_CXX_FOUND)
  target_link_libraries(ltsg_cli_common PUBLIC MPI::MPI_CXX)
  target_compile_definitions(ltsg_cli_common PUBLIC LTSG_HAVE_MPI=1)
endif()
ltsg_register_layer(cli_common "" SOURCES program.cpp DEPENDS ltsg::common)
ltsg_set_warnings(ltsg_cli_common)
ltsg_apply_sanitizers(ltsg_cli_common)

add_executable(ltsg_cli main.cpp simulate.cpp printing.cpp gains.cpp keys.cpp campaign.cpp
                        merge.cpp dataset.cpp inspect.cpp report.cpp export_governor.cpp)
set_target_properties(ltsg_cli PROPERTIES OUTPUT_NAME ltsg)
target_link_libraries(ltsg_cli PRIVATE ltsg_cli_common ltsg::ltsg nlohmann_json::nlohmann_json)
ltsg_register_layer(cli "" SOURCES main.cpp simulate.cpp printing.cpp gains.cpp keys.cpp
                    campaign.cpp merge.cpp dataset.cpp inspect.cpp report.cpp export_governor.cpp
                    DEPENDS ltsg::cli_common ltsg::run)
ltsg_set_warnings(ltsg_cli)
ltsg_apply_sanitizers(ltsg_cli)
# ltsg report runs scripts/report_figures.py and report_html.py (installed to share/ltsg/scripts)
# with LTSG_PYTHON (top-level CMakeLists.txt; run/report_writer.cpp).
install(TARGETS ltsg_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(FILES ${PROJECT_SOURCE_DIR}/scripts/report_figures.py
              ${PROJECT_SOURCE_DIR}/scripts/report_html.py
        DESTINATION ${CMAKE_INSTALL_DATADIR}/ltsg/scripts)

if(LTSG_WITH_TORCH)
  add_executable(ltsg_train_cli train_main.cpp train.cpp learn.cpp)
  set_target_properties(ltsg_train_cli PROPERTIES OUTPUT_NAME ltsg-train)
  target_link_libraries(ltsg_train_cli PRIVATE ltsg_cli_common ltsg::train ltsg::io)
  ltsg_register_layer(train_cli "" SOURCES train_main.cpp train.cpp learn.cpp
                      DEPENDS ltsg::cli_common ltsg::train)
  ltsg_set_warnings(ltsg_train_cli)
  ltsg_apply_sanitizers(ltsg_train_cli)
  install(TARGETS ltsg_train_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()

# Man pages from --help and --version (help2man, Debian package; make deps installs it).
find_program(LTSG_HELP2MAN help2man)
if(LTSG_HELP2MAN AND NOT LTSG_SANITIZE)
  set(_man ${CMAKE_CURRENT_BINARY_DIR}/man)
  add_custom_command(
    OUTPUT ${_man}/ltsg.1
    COMMAND ${CMAKE_COMMAND} -E make_directory ${_man}
    COMMAND ${LTSG_HELP2MAN} --no-info --no-discard-stderr --section 1
            --name "constraint-enforcing rendezvous and docking with the Time Shift Governor"
            --output ${_man}/ltsg.1 $<TARGET_FILE:ltsg_cli>
    DEPENDS ltsg_cli
    COMMENT "help2man: ltsg.1" VERBATIM)
  set(_pages ${_man}/ltsg.1)
  if(TARGET ltsg_train_cli)
    add_custom_command(
      OUTPUT ${_man}/ltsg-train.1
      COMMAND ${CMAKE_COMMAND} -E make_directory ${_man}
      COMMAND ${LTSG_HELP2MAN} --no-info --no-discard-stderr --section 1
              --name "train the time-shift predictor of ltsg (LibTorch)"
              --output ${_man}/ltsg-train.1 $<TARGET_FILE:ltsg_train_cli>
      DEPENDS ltsg_train_cli
      COMMENT "help2man: ltsg-train.1" VERBATIM)
    list(APPEND _pages ${_man}/ltsg-train.1)
  endif()
  add_custom_target(ltsg_man ALL DEPENDS ${_pages})
  install(FILES ${_pages} DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)
endif()
