find_package(GTest REQUIRED)
include(GoogleTest)

# The tests keep reconstructed bone surfaces in the build folder, not in the user's cache
# (mjm/case/reconstruction_store.hpp): a clean build starts without any.
set(mjm_test_env "MJM_SURFACE_CACHE=${CMAKE_BINARY_DIR}/surface_cache")

# Every test has a ctest label (docs/testing.md): `unit` (a function or a model in-process),
# `scenario` (the mjm executable end to end), `regression` (golden files), or `slow` for those
# named in slow_<binary> below (10 s or more in the optimised build on two cores, measured),
# and in the sanitizer build also those in sanitize_slow_<binary> (40 s or more there).
# `ctest -L unit`, `ctest -LE slow`; ctest prints the time per label at the end.
# The slow tests carry a COST: on a clean clone ctest has no timings of its own yet and would
# start them in the order they are listed; started first, the rest fill the other core.
set(slow_test_app
  Diagnose.HiddenLigamentDampingInTheHeadNeckModel
  Diagnose.HiddenArticularContactIsNamedWithItsStiffness
  Diagnose.HiddenSwayAndAxialSlideOfTheUlnaAreBothNamed
  ForearmContact.RadiusTurnsAboutTheClassicalAxisWithBothJointsLoaded
  ForearmAnatomical.SweepsWithBothJointsLoadedAboutTheClassicalAxis
  HeadNeckAnatomical.FacetsOpenAtTheNeutralPoseCarryTheRearImpactsExtension
  HeadNeckAnatomical.DigitisedBonesGiveTheRearImpactOfTheSourceBones
  HeadNeckAnatomical.CalibratedC4C5AndC5C6MissExtensionByTheirFacets
  HeadNeckAnatomical.CalibratedC6C7MissesExtensionByItsFacets
  HeadNeckAnatomical.CalibratedC7T1FollowsItsTargetWithTheFacets
  HeadNeckAnatomical.CalibratedC0C1FollowsItsTargetWithTheFacets
  HeadNeckAnatomical.CalibratedC1C2FollowsItsTargetWithTheFacets
  HeadNeckAnatomical.CalibratedC2C3AndC3C4FollowTheirTargetsWithTheFacets
  HeadNeckAnatomical.CalibratedLateralBendingFollowsPanjabiWhereTheFacetsAllow
  HeadNeckAnatomical.CalibratedAxialRotationFollowsPanjabiButAtC1C2AndC4C5)
set(slow_test_contact MeshContact.BlockOnAnInclineSticksBelowAtanMuAndSlidesAbove)
set(slow_test_studies BaseCase.EveryTypedValueOfTheCasesMakesTheModelItsTreeMakes
  BaseCase.EveryTypedValueOfTheForearmCasesMakesTheModelItsTreeMakes)
set(sanitize_slow_test_forearm ForearmMultibody.RelaxationSweepAgreesWithTheClosedForm)
set(sanitize_slow_test_app Cyclic.ShippedCaseReproducesTheReadmeTable)
# Not run in the sanitizer build: these three diagnose scenarios take 100-146 s each there (530 s
# of CPU together, measured), while the same diagnose code runs under the sanitizers in the
# pendulum diagnoses and their models' elements, contact and meshes in the unit tests. Nor is
# the anatomical neck's rear impact (15.6 s optimised, 17 contact regions over 0.14 s): its
# contact and region coherence run under the sanitizers in test_contact, nor its digitised twin
# (nine reconstructions, 22 s optimised, then the same run: the digitiser, reconstruction and
# store run under the sanitizers in test_geometry and test_case). Nor are the anatomical
# neck's calibration checks (4-48 s each optimised, Newton's method on facet segments): the
# calibration's code runs under the sanitizers in the Calibrate tests.
set(optimised_only_test_app
  HeadNeckAnatomical.FacetsOpenAtTheNeutralPoseCarryTheRearImpactsExtension
  HeadNeckAnatomical.DigitisedBonesGiveTheRearImpactOfTheSourceBones
  HeadNeckAnatomical.CalibratedC4C5AndC5C6MissExtensionByTheirFacets
  HeadNeckAnatomical.CalibratedC6C7MissesExtensionByItsFacets
  HeadNeckAnatomical.CalibratedC7T1FollowsItsTargetWithTheFacets
  HeadNeckAnatomical.CalibratedC0C1FollowsItsTargetWithTheFacets
  HeadNeckAnatomical.CalibratedC1C2FollowsItsTargetWithTheFacets
  HeadNeckAnatomical.CalibratedC2C3AndC3C4FollowTheirTargetsWithTheFacets
  HeadNeckAnatomical.CalibratedLateralBendingFollowsPanjabiWhereTheFacetsAllow
  HeadNeckAnatomical.CalibratedAxialRotationFollowsPanjabiButAtC1C2AndC4C5
  Diagnose.HiddenSwayAndAxialSlideOfTheUlnaAreBothNamed
  Diagnose.HiddenArticularContactIsNamedWithItsStiffness
  Diagnose.HiddenLigamentDampingInTheHeadNeckModel)

function(mjm_test name label)
  add_executable(${name} ${ARGN} ${CMAKE_CURRENT_SOURCE_DIR}/test_main.cpp)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE mjm_all GTest::gtest)
  target_compile_definitions(${name} PRIVATE MJM_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
  # the first target of a label precompiles the headers, the others reuse its PCH (same flags;
  # a target of one or two units would spend more on its own PCH than it saves)
  get_property(donor GLOBAL PROPERTY mjm_pch_donor_${label})
  if(NOT donor)
    mjm_precompile(${name} <gtest/gtest.h> ${mjm_pch_eigen} <filesystem> <fstream> <sstream>
      <nlohmann/json.hpp>)
    set_property(GLOBAL PROPERTY mjm_pch_donor_${label} ${name})
  elseif(MJM_PCH)
    target_precompile_headers(${name} REUSE_FROM ${donor})
  endif()
  set(slow ${slow_${name}})
  set(skip "")
  if(MJM_SANITIZE)
    list(APPEND slow ${sanitize_slow_${name}})
    set(skip ${optimised_only_${name}})
    if(skip)
      list(REMOVE_ITEM slow ${skip})
    endif()
  endif()
  if(slow)  # discovered twice: the slow tests, then the others
    list(JOIN slow ":" filter)
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 TEST_FILTER "${filter}"
      PROPERTIES LABELS slow COST 1000 ENVIRONMENT "${mjm_test_env}")
  endif()
  set(others ${slow} ${skip})
  if(others)
    list(JOIN others ":" filter)
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 TEST_FILTER "-${filter}"
      PROPERTIES LABELS ${label} ENVIRONMENT "${mjm_test_env}")
  else()
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ${label}
      ENVIRONMENT "${mjm_test_env}")
  endif()
endfunction()

mjm_test(test_core unit
  core/test_time_function.cpp
  core/test_rigid_body.cpp
  core/test_oscillator.cpp
  core/test_convergence.cpp
  core/test_prescribed.cpp
  core/test_stability.cpp
  core/test_divergence.cpp
  core/test_worker_pool.cpp)
# own binary: it replaces the global operator new (not under AddressSanitizer, which owns it)
if(NOT MJM_SANITIZE)
  mjm_test(test_no_allocation unit core/test_no_allocation.cpp)
  target_link_libraries(test_no_allocation PRIVATE mjm_contact mjm_geometry)
endif()
mjm_test(test_tissues unit
  tissues/test_bushing.cpp
  tissues/test_energy_balance.cpp
  tissues/test_force_laws.cpp
  tissues/test_path.cpp
  tissues/test_ligament.cpp
  tissues/test_penalty_joint.cpp
  tissues/test_joint_limit_muscle.cpp)
mjm_test(test_geometry unit geometry/test_geometry.cpp geometry/test_digitise.cpp)
target_link_libraries(test_geometry PRIVATE mjm_geometry)
mjm_test(test_contact unit contact/test_contact.cpp)
target_link_libraries(test_contact PRIVATE mjm_contact mjm_geometry)
mjm_test(test_analysis unit analysis/test_joint_analysis.cpp analysis/test_compare.cpp analysis/test_iso18571.cpp analysis/test_helical_axis.cpp)
target_compile_definitions(test_analysis PRIVATE MJM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
mjm_test(test_case unit
  case/test_units.cpp
  case/test_parser.cpp
  case/test_tissue_types.cpp
  case/test_reconstruction_store.cpp)
target_compile_definitions(test_case PRIVATE MJM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# The scenarios: the mjm executable end to end. test_determinism (the recorded output hashes and
# checkpoint/resume) is its own binary so that the Debug step of .ci/run builds only it and mjm.
function(mjm_scenario_test name)
  mjm_test(${name} scenario ${ARGN})
  target_compile_definitions(${name} PRIVATE MJM_EXE="$<TARGET_FILE:mjm>"
    MJM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_libraries(${name} PRIVATE nlohmann_json::nlohmann_json)
  add_dependencies(${name} mjm)
endfunction()
# test_determinism first: it makes the scenarios' precompiled header, which test_app reuses (the
# other way round, the Debug step would build test_app for its PCH)
mjm_scenario_test(test_determinism app/test_determinism.cpp app/test_checkpoint.cpp)
mjm_scenario_test(test_osim osim/test_osim.cpp)
mjm_scenario_test(test_app app/test_cli.cpp app/test_sweep.cpp app/test_diagnose.cpp
  app/test_calibrate.cpp app/test_cyclic.cpp app/test_static.cpp app/test_data.cpp
  app/test_headneck_pmhs.cpp app/test_headneck_anatomical.cpp)

# Golden-file regressions (mjm regress): every case under cases/regression with a
# <case>.golden folder beside it is run and compared column by column.
file(GLOB regression_cases CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/cases/regression/*.yaml)
foreach(kase ${regression_cases})
  get_filename_component(stem ${kase} NAME_WE)
  get_filename_component(dir ${kase} DIRECTORY)
  if(EXISTS ${dir}/${stem}.golden)
    add_test(NAME regress.${stem} COMMAND mjm regress ${kase} --golden ${dir}/${stem}.golden)
    set_tests_properties(regress.${stem} PROPERTIES LABELS regression)
  endif()
endforeach()

mjm_test(test_forearm unit forearm/test_surrogate.cpp)
target_link_libraries(test_forearm PRIVATE mjm_forearm mjm_analysis)
target_compile_definitions(test_forearm PRIVATE MJM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

mjm_test(test_studies unit studies/test_case_variants.cpp studies/test_model_expression.cpp)
target_compile_definitions(test_studies PRIVATE MJM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The Python package's tests (pytest, Debian's python3-pytest), one ctest per file, against the
# package in build/python and the mjm executable.
if(MJM_BUILD_PYTHON)
  file(GLOB python_tests RELATIVE ${CMAKE_CURRENT_SOURCE_DIR}/python
    ${CMAKE_CURRENT_SOURCE_DIR}/python/test_*.py)
  foreach(f ${python_tests})
    string(REGEX REPLACE "\\.py$" "" name ${f})
    add_test(NAME python.${name}
      COMMAND ${MJM_PYTHON} -m pytest -q -p no:cacheprovider ${f}
      WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/python)
    set_tests_properties(python.${name} PROPERTIES LABELS python
      ENVIRONMENT "PYTHONPATH=${MJM_PYTHON_PATH};MJM_EXE=$<TARGET_FILE:mjm>;MJM_SOURCE_DIR=${PROJECT_SOURCE_DIR};MPLBACKEND=Agg")
  endforeach()
endif()
