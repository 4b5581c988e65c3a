# LAMMPS parity (tests/lammps/README.md): the engine against a real `lmp` on the paper's scene.
# Label `lammps`. The tests skip loudly, and only when no `lmp` exists.
set(LAMMPS_WORK ${CMAKE_CURRENT_BINARY_DIR}/work)
file(MAKE_DIRECTORY ${LAMMPS_WORK})
# The vibrated case: A = 0.1 d, f = 1 f_g (Gamma = 3.9), in the paper's ranges; its flow is steady
# by t ~ 110 from the loose start, the fixed base's by t ~ 60.
set(LAMMPS_AMPLITUDE 0.1)
set(LAMMPS_FREQUENCY 1.0)
# The strongly vibrated case: A = 0.3 d, f = 3 f_g (Gamma = 107, the paper's Fig. 1), which
# accelerates for hundreds of time units: compared by ensembles of realisations, not batch means.
set(LAMMPS_STRONG_AMPLITUDE 0.3)
set(LAMMPS_STRONG_FREQUENCY 3.0)

add_library(lammps_harness STATIC lammps_harness.cpp steady_flow.cpp)
target_link_libraries(lammps_harness PUBLIC vibrochute_engine)
target_compile_definitions(lammps_harness PUBLIC
  VIBROCHUTE_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
  VIBROCHUTE_LAMMPS_WORK="${LAMMPS_WORK}"
  VIBROCHUTE_LAMMPS_AMPLITUDE=${LAMMPS_AMPLITUDE}
  VIBROCHUTE_LAMMPS_FREQUENCY=${LAMMPS_FREQUENCY}
  VIBROCHUTE_LAMMPS_STRONG_AMPLITUDE=${LAMMPS_STRONG_AMPLITUDE}
  VIBROCHUTE_LAMMPS_STRONG_FREQUENCY=${LAMMPS_STRONG_FREQUENCY})

# (1) forces, (2) trajectories, CLI files: seconds. (3) steady flow: minutes, LAMMPS and the engine
# at once, so CTest books two processors for each of its tests.
add_executable(lammps_tests parity_test.cpp)
add_executable(lammps_steady_tests steady_flow_test.cpp)
foreach(t lammps_tests lammps_steady_tests)
  target_link_libraries(${t} PRIVATE lammps_harness GTest::gtest_main)
  add_dependencies(${t} vibrochute)
endforeach()

# The mid-flow states the checks start from: the paper scene (theta = 26 deg, loose start) run to
# steady flow at dt = 2e-4 by `vibrochute export-lammps`, which also writes the LAMMPS files of the
# same state (the steady-flow checks run those) and the engine's side (--save-state).
set(SPINUP vibrochute export-lammps ${CMAKE_SOURCE_DIR}/campaigns/scenes/paper.toml
           --set run.dt=2e-4 --set run.progress=off)
add_test(NAME lammps.spinup_fixed
         COMMAND ${SPINUP} --time 80 --save-state ${LAMMPS_WORK}/spinup_fixed.h5 --dir ${LAMMPS_WORK}/spinup_fixed)
add_test(NAME lammps.spinup_vibrated
         COMMAND ${SPINUP} --set vibration.amplitude=${LAMMPS_AMPLITUDE} --set vibration.frequency=${LAMMPS_FREQUENCY}
                 --time 120 --save-state ${LAMMPS_WORK}/spinup_vibrated.h5 --dir ${LAMMPS_WORK}/spinup_vibrated)
add_test(NAME lammps.spinup_strong
         COMMAND ${SPINUP} --set vibration.amplitude=${LAMMPS_STRONG_AMPLITUDE}
                 --set vibration.frequency=${LAMMPS_STRONG_FREQUENCY}
                 --time 60 --save-state ${LAMMPS_WORK}/spinup_strong.h5 --dir ${LAMMPS_WORK}/spinup_strong)
set_tests_properties(lammps.spinup_fixed lammps.spinup_vibrated lammps.spinup_strong PROPERTIES
                     LABELS lammps FIXTURES_SETUP lammps_spinup TIMEOUT 300)

gtest_discover_tests(lammps_tests TEST_PREFIX "lammps."
                     PROPERTIES LABELS lammps FIXTURES_REQUIRED lammps_spinup TIMEOUT 300
                     DISCOVERY_TIMEOUT 60)
gtest_discover_tests(lammps_steady_tests TEST_PREFIX "lammps."
                     PROPERTIES LABELS lammps FIXTURES_REQUIRED lammps_spinup TIMEOUT 900 PROCESSORS 2
                     DISCOVERY_TIMEOUT 60)

# `make validate`: the long comparison at the paper's dt (not part of ctest).
add_executable(lammps_validate validate.cpp)
target_link_libraries(lammps_validate PRIVATE lammps_harness)

# LIGGGHTS 3.8, the peer bench's second peer, on the exporter's LIGGGHTS script (README.md,
# "LIGGGHTS"): under a minute; skipped loudly when no `liggghts` exists.
add_executable(liggghts_tests liggghts_test.cpp)
target_link_libraries(liggghts_tests PRIVATE lammps_harness GTest::gtest_main)
gtest_discover_tests(liggghts_tests TEST_PREFIX "lammps."
                     PROPERTIES LABELS lammps FIXTURES_REQUIRED lammps_spinup TIMEOUT 300
                     DISCOVERY_TIMEOUT 60)

# `run --engine lammps` (app/lammps_run.hpp): LAMMPS steps, the engine observes. Its refusals need no
# LAMMPS (label cli); the trajectory (seconds) and steady-flow (minutes, dt = 4e-4) agreement with the
# engine's own runs, and Fig. 2's smoke campaign on LAMMPS (40 s), are peer checks (label lammps, 2 processors: LAMMPS runs on 2 ranks); the
# 64 000-grain scene stopped, resumed and reduced is label long (lammps_engine_test.py says each).
set(LAMMPS_ENGINE_TEST ${DEBIAN_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/lammps_engine_test.py $<TARGET_FILE:vibrochute>
                       ${CMAKE_SOURCE_DIR})
add_test(NAME cli.lammps_engine_refusals COMMAND ${LAMMPS_ENGINE_TEST} ${LAMMPS_WORK}/engine_refusals refusals)
set_tests_properties(cli.lammps_engine_refusals PROPERTIES LABELS cli TIMEOUT 120)
add_test(NAME lammps.engine_trajectory COMMAND ${LAMMPS_ENGINE_TEST} ${LAMMPS_WORK}/engine_trajectory trajectory)
add_test(NAME lammps.engine_steady_flow COMMAND ${LAMMPS_ENGINE_TEST} ${LAMMPS_WORK}/engine_steady steady)
add_test(NAME lammps.engine_campaign COMMAND ${LAMMPS_ENGINE_TEST} ${LAMMPS_WORK}/engine_campaign campaign)
set_tests_properties(lammps.engine_trajectory lammps.engine_steady_flow lammps.engine_campaign PROPERTIES
                     LABELS lammps PROCESSORS 2 SKIP_RETURN_CODE 77 TIMEOUT 1800)
add_test(NAME long.lammps_engine_big_scene COMMAND ${LAMMPS_ENGINE_TEST} ${LAMMPS_WORK}/engine_big big)
set_tests_properties(long.lammps_engine_big_scene PROPERTIES LABELS long PROCESSORS 2 SKIP_RETURN_CODE 77
                     TIMEOUT 7200)
