find_package(GTest REQUIRED)
include(GoogleTest)

# unit: fast, analytic answers; physics: short simulations with measured quantities; long: opt-in
# runs of minutes (1e6-step energy conservation, the hard cases for many cycles), left out of the
# release preset (`ctest --preset long` or `make test-long` runs them).
foreach(kind unit physics cli long)
  file(GLOB ${kind}_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${kind}/*.cpp)
  if(${kind}_SOURCES)
    add_executable(${kind}_tests ${${kind}_SOURCES})
    target_link_libraries(${kind}_tests PRIVATE vibrochute_engine GTest::gtest_main)
    target_include_directories(${kind}_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})  # tests/same_bits.hpp
    target_compile_definitions(${kind}_tests PRIVATE
      VIBROCHUTE_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
      VIBROCHUTE_BINARY="$<TARGET_FILE:vibrochute>")
    add_dependencies(${kind}_tests vibrochute)
    gtest_discover_tests(${kind}_tests PROPERTIES LABELS ${kind} DISCOVERY_TIMEOUT 60)
  endif()
endforeach()

# The README's first promise: the paper scene runs for 5 time units and h5py reads the file.
find_program(DEBIAN_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
# Its exit code and its last progress line both count (tests/cli/expect_output.sh).
add_test(NAME cli.paper_scene_short_run
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/expect_output.sh "run done: 100000 steps"
                 $<TARGET_FILE:vibrochute> run ${CMAKE_SOURCE_DIR}/campaigns/scenes/paper.toml --set run.duration=5
                 --set run.progress=on --out ${CMAKE_CURRENT_BINARY_DIR}/paper_short.h5)
set_tests_properties(cli.paper_scene_short_run PROPERTIES LABELS cli FIXTURES_SETUP paper_short)
add_test(NAME cli.h5py_reads_run_file
         COMMAND ${DEBIAN_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/cli/check_run_file.py ${CMAKE_CURRENT_BINARY_DIR}/paper_short.h5)
set_tests_properties(cli.h5py_reads_run_file PROPERTIES LABELS cli FIXTURES_REQUIRED paper_short)

# Frames read back by the tools users open them with (tests/readers/, label `readers`): one short
# vibrated run with frames (8 a vibration cycle, 25 frames), then ParaView's Xdmf3 readers (pvpython),
# LAMMPS's read_dump, ASE's extended XYZ reader and ffprobe on the movie.
set(READERS_DIR ${CMAKE_CURRENT_BINARY_DIR}/readers)
file(MAKE_DIRECTORY ${READERS_DIR})
add_test(NAME readers.frames_run
         COMMAND vibrochute run ${CMAKE_SOURCE_DIR}/campaigns/scenes/paper.toml --set run.duration=1
                 --set vibration.amplitude=0.3 --set vibration.frequency=3 --set steady.mode=off
                 --set frames.interval=0.041666666666666664 --set run.progress=off --out ${READERS_DIR}/run.h5)
set_tests_properties(readers.frames_run PROPERTIES LABELS readers FIXTURES_SETUP frames_run)
add_test(NAME readers.paraview_opens_xdmf COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/readers/paraview_test.sh ${READERS_DIR}/run.h5)
set_tests_properties(readers.paraview_opens_xdmf PROPERTIES LABELS readers FIXTURES_REQUIRED frames_run
                     SKIP_RETURN_CODE 77 TIMEOUT 600)
add_test(NAME readers.lammps_reads_dump
         COMMAND ${DEBIAN_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/readers/lammps_reads_dump.py $<TARGET_FILE:vibrochute>
                 ${READERS_DIR}/run.h5 ${READERS_DIR}/lammps)
set_tests_properties(readers.lammps_reads_dump PROPERTIES LABELS readers FIXTURES_REQUIRED frames_run)
add_test(NAME readers.ase_reads_extxyz
         COMMAND ${DEBIAN_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/readers/ase_reads_extxyz.py $<TARGET_FILE:vibrochute>
                 ${READERS_DIR}/run.h5 ${READERS_DIR}/ase)
set_tests_properties(readers.ase_reads_extxyz PROPERTIES LABELS readers FIXTURES_REQUIRED frames_run)
add_test(NAME readers.movie_frame_count
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/readers/movie_test.sh $<TARGET_FILE:vibrochute> ${READERS_DIR}/run.h5
                 ${READERS_DIR}/movie)
set_tests_properties(readers.movie_frame_count PROPERTIES LABELS readers FIXTURES_REQUIRED frames_run TIMEOUT 600)
if(NOT EXISTS /usr/bin/pvpython)
  message(STATUS "readers.paraview_opens_xdmf needs pvpython (paraview python3-paraview: make deps); it fails "
                 "without it unless NO_PARAVIEW=1 opts out")
endif()

# The published results (results/paper/, README Results): of the engine's physics version, and every
# figure redrawn from them by `make results`. Skipped while nothing is published.
add_test(NAME results.published
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/results/check_results.sh $<TARGET_FILE:vibrochute> ${CMAKE_SOURCE_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/results)
set_tests_properties(results.published PROPERTIES LABELS cli SKIP_RETURN_CODE 77)
# `make publish`, figure by figure, on hand-made tables: what it keeps, replaces and refuses.
add_test(NAME results.publish_by_figure
         COMMAND ${DEBIAN_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/results/publish_test.py $<TARGET_FILE:vibrochute> ${CMAKE_SOURCE_DIR})
set_tests_properties(results.publish_by_figure PROPERTIES LABELS cli)

# Warm starts and the coarse-dt approach against cold runs at the paper's dt (README, The coarse-dt
# approach): hours from nothing, so label long.
add_test(NAME long.transient_validation COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/long/transient_validation.sh ${CMAKE_SOURCE_DIR})
set_tests_properties(long.transient_validation PROPERTIES LABELS long TIMEOUT 36000)

# LAMMPS parity checks (tests/lammps/CMakeLists.txt), label `lammps`.
add_subdirectory(lammps)

# CI regression (tests/regression/README.md): an ensemble of 3 realisations from other seeds against
# the reference ensembles of campaigns/regression.toml (figures/reference/regression/) must pass; the
# same with mu + 10 % or gamma_n + 20 % (the planted faults) must fail. Each runs its cases nproc at once.
set(REGRESSION ${CMAKE_CURRENT_SOURCE_DIR}/regression/run_regression.sh $<TARGET_FILE:vibrochute> ${CMAKE_SOURCE_DIR})
add_test(NAME regression.curves COMMAND ${REGRESSION} ${CMAKE_CURRENT_BINARY_DIR}/regression null)
add_test(NAME regression.planted_friction
         COMMAND ${REGRESSION} ${CMAKE_CURRENT_BINARY_DIR}/regression_friction differ
                 ${CMAKE_CURRENT_SOURCE_DIR}/regression/friction.toml)
add_test(NAME regression.planted_damping
         COMMAND ${REGRESSION} ${CMAKE_CURRENT_BINARY_DIR}/regression_damping differ
                 ${CMAKE_CURRENT_SOURCE_DIR}/regression/damping.toml)
set_tests_properties(regression.curves regression.planted_friction regression.planted_damping PROPERTIES
                     LABELS regression TIMEOUT 1200 PROCESSORS 2)

# The accuracy-cost study in miniature (`make fig-cost FIDELITY=smoke`): 18 short runs, the table, the figure.
add_test(NAME regression.cost_study_smoke
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/regression/run_cost_smoke.sh $<TARGET_FILE:vibrochute>
                 ${CMAKE_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/cost_smoke)
set_tests_properties(regression.cost_study_smoke PROPERTIES LABELS regression TIMEOUT 900)

# Chains under make (tests/campaign/run_chain_test.sh): a failed link stops only the links after it,
# a stale one reruns alone, every link starts from its predecessor's final state. About 15 s.
add_test(NAME campaign.chains_under_make
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/campaign/run_chain_test.sh $<TARGET_FILE:vibrochute> ${CMAKE_SOURCE_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/chains)
set_tests_properties(campaign.chains_under_make PROPERTIES LABELS campaign TIMEOUT 600)
# Two run-case of one case at once: the second waits and skips; a killed holder is taken over.
add_test(NAME campaign.concurrent_run_case
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/campaign/concurrent_run_case_test.sh $<TARGET_FILE:vibrochute>
                 ${CMAKE_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/concurrent)
set_tests_properties(campaign.concurrent_run_case PROPERTIES LABELS campaign TIMEOUT 300)

# The house: every C++ source as clang-format writes it (`make format`).
add_test(NAME house.clang_format COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/house/check_format.sh ${CMAKE_SOURCE_DIR})
set_tests_properties(house.clang_format PROPERTIES LABELS cli)
# The layers: no include points up (README, Architecture).
add_test(NAME house.layers COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/house/check_layers.py ${CMAKE_SOURCE_DIR})
set_tests_properties(house.layers PROPERTIES LABELS cli)
# The job-array script is shell: it and the task body it embeds pass shellcheck.
add_test(NAME slurm.task_script_shellcheck
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/slurm/shellcheck_task_script.sh $<TARGET_FILE:vibrochute> ${CMAKE_SOURCE_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/shellcheck)
set_tests_properties(slurm.task_script_shellcheck PROPERTIES LABELS cli)
# A campaign on a real Slurm (tests/slurm/run_slurm_test.sh): a one-node cluster on localhost from
# Debian's slurm-wlm and munge runs the smoke tier of tests/slurm/campaign.toml as a job array, with a
# task stopped and resumed twice, and its products equal the local make's bit for bit. About a minute.
# Label `slurm`; skipped (exit 77, the reason in its output) without the packages or without root.
add_test(NAME slurm.job_array
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/slurm/run_slurm_test.sh $<TARGET_FILE:vibrochute> ${CMAKE_SOURCE_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/slurm)
set_tests_properties(slurm.job_array PROPERTIES LABELS slurm TIMEOUT 900 SKIP_RETURN_CODE 77)
# Chains on a real Slurm (tests/slurm/run_slurm_chain_test.sh): one array per link position with
# aftercorr dependencies; a failed link cancels only the links after it; bit for bit as make. ~40 s.
add_test(NAME slurm.chains
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/slurm/run_slurm_chain_test.sh $<TARGET_FILE:vibrochute> ${CMAKE_SOURCE_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/slurm_chains)
set_tests_properties(slurm.chains PROPERTIES LABELS slurm TIMEOUT 900 SKIP_RETURN_CODE 77 RESOURCE_LOCK slurm_cluster)
set_tests_properties(slurm.job_array PROPERTIES RESOURCE_LOCK slurm_cluster)
find_program(SLURMCTLD_PROGRAM slurmctld PATHS /usr/sbin /sbin)
find_program(MUNGED_PROGRAM munged PATHS /usr/sbin /sbin)
if(NOT SLURMCTLD_PROGRAM OR NOT MUNGED_PROGRAM)
  message(STATUS "slurm.job_array will be skipped: no slurmctld or munged (install slurm-wlm munge: make deps)")
endif()

# `make claims`: the machinery of figures/claims.py on hand-made tables with planted answers.
add_test(NAME claims.machinery COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/tests/regression/claims_test.py)
set_tests_properties(claims.machinery PROPERTIES LABELS regression)
