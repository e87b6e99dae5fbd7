find_package(GTest REQUIRED)
include(GoogleTest)
if(VKSERVO_FUZZ)
  add_subdirectory(fuzz)
endif()

add_library(vkservo_test_support STATIC vulkan_fixture.cpp)
target_link_libraries(vkservo_test_support PUBLIC vkservo_network vkservo_reference GTest::gtest)

# One program per part of the house; CTest runs each test case as its own process. Their
# tests carry the label "device": scripts/test.sh runs those again on Mesa 25's lavapipe.
function(vkservo_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE vkservo_test_support GTest::gtest_main)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300 LABELS device)
endfunction()

vkservo_test(runtime_tests runtime_device_test.cpp runtime_pipeline_test.cpp runtime_sequence_test.cpp
  runtime_fault_test.cpp shader_interface_test.cpp)
target_compile_definitions(runtime_tests PRIVATE VKSERVO_GLSLANG="${GLSLANG_VALIDATOR}"
  VKSERVO_SHADER_MANIFEST="${CMAKE_BINARY_DIR}/shaders/generated/shader_manifest.txt")
vkservo_test(op_tests conv2d_test.cpp maxpool2d_test.cpp lrn_test.cpp dense_test.cpp layer_chain_test.cpp fp16_storage_test.cpp
  dense_chain_test.cpp lrn_maxpool_test.cpp)
vkservo_test(network_tests activation_plan_test.cpp siamese_program_test.cpp kernel_tuner_test.cpp
  kernel_variants_test.cpp)
target_compile_definitions(network_tests PRIVATE VKSERVO_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
vkservo_test(onnx_tests onnx_import_test.cpp)
# Exports as PyTorch writes them, generated into the build tree first (needs Debian's
# python3-torch and python3-torchvision; 13 s here).
set(onnx_exports ${CMAKE_CURRENT_BINARY_DIR}/onnx-exports)
add_test(NAME onnx_exports.generate COMMAND env LD_PRELOAD=/usr/lib/x86_64-linux-gnu/libtcmalloc_minimal.so.4
  /usr/bin/python3 ${CMAKE_SOURCE_DIR}/tools/make_export_fixtures.py --out ${onnx_exports})
set_tests_properties(onnx_exports.generate PROPERTIES FIXTURES_SETUP onnx_exports TIMEOUT 300)
add_executable(onnx_export_tests onnx_export_test.cpp)
target_link_libraries(onnx_export_tests PRIVATE vkservo_test_support GTest::gtest_main)
target_compile_definitions(onnx_export_tests PRIVATE VKSERVO_EXPORT_DIR="${onnx_exports}"
  VKSERVO_FIXTURE_DIR="${CMAKE_CURRENT_SOURCE_DIR}/fixtures")
gtest_discover_tests(onnx_export_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300 LABELS device FIXTURES_REQUIRED onnx_exports)
add_test(NAME readme.importer_table COMMAND sh -c "/usr/bin/python3 '${CMAKE_SOURCE_DIR}/tools/make_export_fixtures.py' --list \
--out '${onnx_exports}' > '${CMAKE_CURRENT_BINARY_DIR}/export-list.txt' && \
python3 '${CMAKE_CURRENT_SOURCE_DIR}/readme_importer_table.py' '${CMAKE_SOURCE_DIR}/docs/reference.md' '${CMAKE_CURRENT_BINARY_DIR}/export-list.txt'")
vkservo_test(pose_tests pose_preprocess_test.cpp device_limits_test.cpp network_check_test.cpp)
target_link_libraries(pose_tests PRIVATE vkservo_servo)
vkservo_test(shipped_model_tests shipped_model_test.cpp)
vkservo_test(estimator_tests user_header_test.cpp estimator_test.cpp evaluation_test.cpp one_shot_forecast_test.cpp
  track_video_test.cpp)
target_link_libraries(estimator_tests PRIVATE vkservo_eval)
target_compile_definitions(estimator_tests PRIVATE VKSERVO_FIXTURE_DIR="${CMAKE_CURRENT_SOURCE_DIR}/fixtures"
  VKSERVO_TEST_WORK_DIR="${CMAKE_CURRENT_BINARY_DIR}")
target_link_libraries(shipped_model_tests PRIVATE vkservo_eval)
target_compile_definitions(shipped_model_tests PRIVATE VKSERVO_MODEL_DIR="${CMAKE_SOURCE_DIR}/models")

# Without a device the device tests skip with a message, and under VKSERVO_REQUIRE_DEVICE=1
# (.ci/run) they fail: a CI machine without lavapipe or the validation layer cannot pass.
add_test(NAME device.missing_skips COMMAND runtime_tests --gtest_filter=SequenceTest.ReplayUsesTheNewInput)
set_tests_properties(device.missing_skips PROPERTIES ENVIRONMENT "VK_ICD_FILENAMES=/nonexistent.json;VKSERVO_REQUIRE_DEVICE=0"
  PASS_REGULAR_EXPRESSION "no Vulkan device: .*1 test.*SKIPPED")
add_test(NAME device.missing_fails_when_required COMMAND sh -c "VK_ICD_FILENAMES=/nonexistent.json VKSERVO_REQUIRE_DEVICE=1 \
'$<TARGET_FILE:runtime_tests>' --gtest_filter=SequenceTest.ReplayUsesTheNewInput; echo status=$?")
set_tests_properties(device.missing_fails_when_required PROPERTIES
  PASS_REGULAR_EXPRESSION "VKSERVO_REQUIRE_DEVICE=1, but no Vulkan device.*1 FAILED TEST.*status=1")

# servo/ tests: no Vulkan device, no network.
function(vkservo_servo_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE vkservo_sim GTest::gtest_main)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
endfunction()
vkservo_servo_test(servo_tests servo_pose_test.cpp servo_loop_test.cpp servo_sim_test.cpp known_tilt_test.cpp
  insertion_judges_test.cpp frame_poses_test.cpp dataset_shards_test.cpp pbvs_test.cpp
  cascade_estimator_test.cpp core_files_test.cpp page_release_test.cpp)
find_package(OpenCV REQUIRED COMPONENTS calib3d imgcodecs imgproc)
target_link_libraries(servo_tests PRIVATE opencv_calib3d opencv_imgcodecs opencv_imgproc)
find_package(Protobuf REQUIRED)
find_package(ONNX REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS dnn)
target_link_libraries(onnx_tests PRIVATE onnx_proto opencv_dnn)
target_compile_definitions(onnx_tests PRIVATE VKSERVO_FIXTURE_DIR="${CMAKE_CURRENT_SOURCE_DIR}/fixtures")

# The CLI end to end on the fixtures, under validation: JSON out; a bad path is an error.
if(TARGET vkservo_cli)
  set(images ${CMAKE_CURRENT_SOURCE_DIR}/fixtures/scene_ref.png ${CMAKE_CURRENT_SOURCE_DIR}/fixtures/scene_cur.png)
  add_test(NAME cli.estimate COMMAND vkservo_cli estimate --model ${CMAKE_CURRENT_SOURCE_DIR}/fixtures/paper_small.onnx ${images})
  set_tests_properties(cli.estimate PROPERTIES ENVIRONMENT "VKSERVO_VALIDATION=1;VKSERVO_CACHE_DIR=none"
    PASS_REGULAR_EXPRESSION "\"translation_mm\": \\[[-0-9.]+, [-0-9.]+, [-0-9.]+\\]"
    FAIL_REGULAR_EXPRESSION "validation (error|warning)")
  add_test(NAME cli.info COMMAND vkservo_cli info --model ${CMAKE_CURRENT_SOURCE_DIR}/fixtures/vsnet_small.onnx)
  set_tests_properties(cli.info PROPERTIES ENVIRONMENT "VKSERVO_VALIDATION=1;VKSERVO_CACHE_DIR=none"
    PASS_REGULAR_EXPRESSION "planned from lifetimes" FAIL_REGULAR_EXPRESSION "validation (error|warning)")
  add_test(NAME cli.estimate_corrupt_model COMMAND vkservo_cli estimate --model ${CMAKE_CURRENT_SOURCE_DIR}/fixtures/paper_small.golden ${images})
  set_tests_properties(cli.estimate_corrupt_model PROPERTIES PASS_REGULAR_EXPRESSION "not an ONNX model")
endif()

# vkservo tune: every variant of every layer timed, the fastest named, the record written.
if(TARGET vkservo_cli)
  add_test(NAME cli.tune COMMAND vkservo_cli tune --model ${CMAKE_CURRENT_SOURCE_DIR}/fixtures/paper_small.onnx)
  set_tests_properties(cli.tune PROPERTIES
    ENVIRONMENT "VKSERVO_VALIDATION=1;VKSERVO_CACHE_DIR=${CMAKE_CURRENT_BINARY_DIR}/cli-tune-cache"
    PASS_REGULAR_EXPRESSION "roofline of this device: [0-9.]+ GFLOP/s.*Conv2d +1x3x[0-9]+x[0-9]+ +(portable|subgroup|texel|texel16|winograd) +[0-9]+ch x [0-9]+[a-z ]+[0-9x]* +[0-9.]+ +[0-9.]+ +[0-9.]+%.*record: .*cli-tune-cache/kernels-"
    FAIL_REGULAR_EXPRESSION "validation (error|warning)")
  add_test(NAME cli.bad_kernel_variable COMMAND vkservo_cli info --model ${CMAKE_CURRENT_SOURCE_DIR}/fixtures/paper_small.onnx)
  set_tests_properties(cli.bad_kernel_variable PROPERTIES ENVIRONMENT "VKSERVO_CONV_KERNEL=fast;VKSERVO_CACHE_DIR=none"
    PASS_REGULAR_EXPRESSION "VKSERVO_CONV_KERNEL: unknown value 'fast' \\(one of auto, portable, subgroup, texel, texel16, texel32, winograd\\)")
endif()

# The simulator commands end to end (no device: the oracle estimator).
if(TARGET vkservo_cli)
  set(sim_out ${CMAKE_CURRENT_BINARY_DIR}/sim-cli)
  add_test(NAME cli.render COMMAND vkservo_cli render --connector C2 --pose 1,2,-3,2,-1,4 --random-lighting --out ${sim_out}-render.png)
  set_tests_properties(cli.render PROPERTIES PASS_REGULAR_EXPRESSION "wrote .*640x480")
  add_test(NAME cli.render_looking_away COMMAND vkservo_cli render --pose 0,0,0,0,80,0 --out ${sim_out}-away.png)
  set_tests_properties(cli.render_looking_away PROPERTIES PASS_REGULAR_EXPRESSION "nothing visible")
  add_test(NAME cli.render_nan_pose COMMAND vkservo_cli render --pose 0,nan,0,0,0,0 --out ${sim_out}-nan.png)
  set_tests_properties(cli.render_nan_pose PROPERTIES PASS_REGULAR_EXPRESSION "not (a )?(finite|number)")
  add_test(NAME cli.render_bad_texture COMMAND vkservo_cli render --texture ${CMAKE_CURRENT_SOURCE_DIR}/fixtures/paper_small.golden
    --texture-size 100 80 --out ${sim_out}-texture.png)
  set_tests_properties(cli.render_bad_texture PROPERTIES PASS_REGULAR_EXPRESSION "paper_small.golden: not a PNG, JPEG, BMP")
  # Bad numbers and paths are refused by the parser or before any work: a message and an
  # exit status of 1 (a bad input) or 2 (a bad command line), never a signal (128 and up).
  function(vkservo_cli_refuses name regex)
    string(REPLACE ";" "' '" quoted "${ARGN}")
    add_test(NAME ${name} COMMAND sh -c "'$<TARGET_FILE:vkservo_cli>' '${quoted}'; s=$?; echo status=$s; [ $s -ge 1 ] && [ $s -le 2 ] && echo refused-cleanly")
    set_tests_properties(${name} PROPERTIES ENVIRONMENT "VKSERVO_CACHE_DIR=none"
      PASS_REGULAR_EXPRESSION "${regex}.*refused-cleanly")
  endfunction()
  vkservo_cli_refuses(cli.render_blur_inf "inf is outside \\[0" render --blur inf --out ${sim_out}-blur.png)
  vkservo_cli_refuses(cli.render_blur_huge "1e5 is outside \\[0" render --blur 1e5 --out ${sim_out}-blur.png)
  vkservo_cli_refuses(cli.render_texture_size_tiny "0.001 is outside" render --texture-size 300 0.001 --out ${sim_out}-t.png)
  vkservo_cli_refuses(cli.render_out_without_extension "not an image file name" render --out ${sim_out}-no-extension)
  vkservo_cli_refuses(cli.render_out_directory "not an image file name" render --out ${CMAKE_CURRENT_BINARY_DIR})
  vkservo_cli_refuses(cli.render_seven_value_pose "more than 6 values" render --pose 0,0,0,0,0,0,7 --out ${sim_out}-7.png)
  vkservo_cli_refuses(cli.render_huge_pose "within \\+-1000 mm" render --pose 1e308,0,0,0,0,0 --out ${sim_out}-far.png)
  vkservo_cli_refuses(cli.servo_start_visible_nan "nan is outside" servo --sim --estimator oracle --start-visible nan --out ${sim_out}-sv)
  vkservo_cli_refuses(cli.servo_negative_noise "-1 is outside" servo --sim --estimator oracle --noise-mm -1 --out ${sim_out}-nn)
  vkservo_cli_refuses(cli.model_that_is_a_device "/dev/zero: not a regular file" info --model /dev/zero)
  # A malformed driver manifest: the no-driver help naming it (the loader says "out of host memory").
  file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/malformed_icd.json "{ \"file_format_version\": ")
  vkservo_cli_refuses(cli.malformed_driver_manifest "no Vulkan device.*malformed driver manifest: check VK_ICD_FILENAMES=.*malformed_icd.json" devices)
  set_property(TEST cli.malformed_driver_manifest APPEND PROPERTY ENVIRONMENT "VK_ICD_FILENAMES=${CMAKE_CURRENT_BINARY_DIR}/malformed_icd.json")
  vkservo_cli_refuses(cli.estimate_missing_image "image /nonexistent.png: No such file or directory" estimate
    --model ${CMAKE_CURRENT_SOURCE_DIR}/fixtures/paper_small.onnx /nonexistent.png /nonexistent.png)
  add_test(NAME cli.servo_oracle COMMAND vkservo_cli servo --sim --estimator oracle --connector B2 --seed 3 --out ${sim_out}-servo)
  set_tests_properties(cli.servo_oracle PROPERTIES PASS_REGULAR_EXPRESSION "converged:.*insertion .*SUCCEEDS")
  # A hard case: 30% of the connector in the first image, ~70 mm away; the trust region
  # takes it back in steps.
  add_test(NAME cli.servo_hard_start COMMAND vkservo_cli servo --sim --estimator oracle --connector A1 --start-visible 0.3
    --seed 2 --out ${sim_out}-servo-hard)
  set_tests_properties(cli.servo_hard_start PROPERTIES PASS_REGULAR_EXPRESSION "converged:.*insertion .*SUCCEEDS")
  # The dataset test writes a fresh directory, then refuses to write over it.
  add_test(NAME cli.dataset COMMAND sh -c "rm -rf '${sim_out}-dataset' && '$<TARGET_FILE:vkservo_cli>' dataset --out '${sim_out}-dataset' --connector A3 --count 30 --seed 2")
  set_tests_properties(cli.dataset PROPERTIES PASS_REGULAR_EXPRESSION "wrote 30 samples")
  add_test(NAME cli.dataset_bad_min_visible COMMAND vkservo_cli dataset --out ${sim_out}-dataset-bad --min-visible 1.5 --count 5)
  set_tests_properties(cli.dataset_bad_min_visible PROPERTIES PASS_REGULAR_EXPRESSION "visible fraction .*must lie in \\[0, 1\\], not 1.5")
  # The parser refuses it now (the library's own check, "ring light ... must lie in [0, 1]",
  # is for callers of servo::sim::CameraModel).
  vkservo_cli_refuses(cli.servo_bad_ring_light "--ring-light: 1.5 is outside \\[0, 1\\]" servo --sim --estimator oracle
    --ring-light 1.5 --out ${sim_out}-servo-bad)
  add_test(NAME cli.dataset_existing_dir COMMAND vkservo_cli dataset --out ${CMAKE_CURRENT_SOURCE_DIR}/fixtures --count 5)
  set_tests_properties(cli.dataset_existing_dir PROPERTIES PASS_REGULAR_EXPRESSION "not empty.*nothing was overwritten")
  # Outputs are never written over, and an output that names a file is refused, before any work.
  vkservo_cli_refuses(cli.servo_out_not_empty "fixtures exists and is not empty" servo --sim --estimator oracle
    --out ${CMAKE_CURRENT_SOURCE_DIR}/fixtures)
  vkservo_cli_refuses(cli.servo_out_is_a_file "scene_ref.png exists and is not a directory" servo --sim --estimator oracle
    --out ${CMAKE_CURRENT_SOURCE_DIR}/fixtures/scene_ref.png)
  vkservo_cli_refuses(cli.eval_out_not_empty "fixtures exists and is not empty" eval
    --model ${CMAKE_CURRENT_SOURCE_DIR}/fixtures/paper_small.onnx --data ${CMAKE_CURRENT_SOURCE_DIR}/fixtures
    --out ${CMAKE_CURRENT_SOURCE_DIR}/fixtures)
  vkservo_cli_refuses(cli.dataset_count_past_the_limit "--count: Value 2000000000 not in range 1 to 1000000" dataset
    --out ${sim_out}-dataset-huge --count 2000000000)
  # An image whose header claims 2^31 x 2^31 pixels: refused by name before decoding.
  vkservo_cli_refuses(cli.estimate_image_claiming_huge_size "huge_header.png: its header claims 2147483648x2147483648" estimate
    --model ${CMAKE_CURRENT_SOURCE_DIR}/fixtures/paper_small.onnx ${CMAKE_CURRENT_SOURCE_DIR}/fixtures/huge_header.png
    ${CMAKE_CURRENT_SOURCE_DIR}/fixtures/scene_cur.png)
  # A dataset killed (SIGKILL) part-way: no dataset directory, its images kept in the
  # hidden staging one; a plain rerun is refused; --resume finishes it, and labels.csv
  # then names exactly the images there.
  set(killed ${CMAKE_CURRENT_BINARY_DIR}/dataset-killed)
  add_test(NAME cli.dataset_killed_then_resumed COMMAND sh -c "rm -rf '${killed}' && mkdir -p '${killed}' && \
'$<TARGET_FILE:vkservo_cli>' dataset --out '${killed}/B1' --connector B1 --count 300 --seed 4 >/dev/null 2>&1 & pid=$!; \
i=0; while [ $(ls '${killed}/.B1.partial' 2>/dev/null | grep -c png) -lt 5 ] && [ $i -lt 600 ]; do sleep 0.05; i=$((i+1)); done; \
kill -9 $pid; wait $pid; [ -e '${killed}/B1' ] || echo no-dataset-after-kill; \
'$<TARGET_FILE:vkservo_cli>' dataset --out '${killed}/B1' --connector B1 --count 300 --seed 4 2>&1 | tail -1; \
'$<TARGET_FILE:vkservo_cli>' dataset --out '${killed}/B1' --connector B1 --count 300 --seed 4 --resume 2>/dev/null && \
echo images=$(ls '${killed}/B1' | grep -c png) rows=$(grep -c png '${killed}/B1/labels.csv') \
leftover=$(ls -A '${killed}' | grep -v '^B1$' | wc -l)")
  set_tests_properties(cli.dataset_killed_then_resumed PROPERTIES TIMEOUT 300 PASS_REGULAR_EXPRESSION
    "no-dataset-after-kill.*holds an interrupted run of this dataset: rerun with --resume.*wrote 300 samples.*images=300 rows=300 leftover=0")
  # The pipeline cache's file replaced by a FIFO (which hung every command) or a directory:
  # said and passed by, the command runs.
  set(odd_cache ${CMAKE_CURRENT_BINARY_DIR}/odd-cache)
  add_test(NAME cli.pipeline_cache_fifo_or_directory COMMAND sh -c "rm -rf '${odd_cache}' && \
VKSERVO_CACHE_DIR='${odd_cache}' '$<TARGET_FILE:vkservo_cli>' info --model '${CMAKE_CURRENT_SOURCE_DIR}/fixtures/paper_small.onnx' >/dev/null && \
f=$(ls '${odd_cache}'/pipelines-*.bin) && rm \"$f\" && mkfifo \"$f\" && \
VKSERVO_CACHE_DIR='${odd_cache}' '$<TARGET_FILE:vkservo_cli>' info --model '${CMAKE_CURRENT_SOURCE_DIR}/fixtures/paper_small.onnx' 2>&1 | grep -E 'pipeline cache|planned' ; \
rm \"$f\" && mkdir \"$f\" && \
VKSERVO_CACHE_DIR='${odd_cache}' '$<TARGET_FILE:vkservo_cli>' info --model '${CMAKE_CURRENT_SOURCE_DIR}/fixtures/paper_small.onnx' 2>&1 | grep -E 'pipeline cache|planned'; echo status=$?")
  set_tests_properties(cli.pipeline_cache_fifo_or_directory PROPERTIES TIMEOUT 120 PASS_REGULAR_EXPRESSION
    "not a regular file .a FIFO.*ignored.*planned.*not a regular file .a directory.*ignored.*planned.*pipeline cache not saved .*pipelines-.*Is a directory")
endif()

# The op, network and importer tests again as on smaller devices (VKSERVO_LIMITS, each
# program in one process; the full-size networks, and each kernel variant forced, run in
# the plain suite): an embedded GPU with 16 MiB bindings and 4-lane subgroups, and Vulkan
# 1.1's minimums where they are meaningful. The same results within the same tolerances,
# with the variants each layer picks under those limits.
set(limit_profiles
  "embedded_gpu@max_storage_buffer_range=16MiB,max_shared=16KiB,max_invocations=128,subgroup=4,fp16=0,max_texel_elements=65536"
  "vulkan_minimum@max_storage_buffer_range=128MiB,max_shared=16KiB,max_invocations=128,subgroup=none,fp16=0,max_texel_elements=65536")
foreach(profile IN LISTS limit_profiles)
  string(REGEX REPLACE "@.*" "" profile_name "${profile}")
  string(REGEX REPLACE ".*@" "" profile_limits "${profile}")
  foreach(program op_tests network_tests onnx_tests)
    add_test(NAME limits.${profile_name}.${program} COMMAND ${program} --gtest_filter=-*Full*:*Variant.*)
    set_tests_properties(limits.${profile_name}.${program} PROPERTIES TIMEOUT 600
      ENVIRONMENT "VKSERVO_LIMITS=${profile_limits};VKSERVO_CACHE_DIR=none")
  endforeach()
endforeach()

# Each library includes only what its layer may (DESIGN.md, "Layers of the house"): core
# below everything, servo and its simulator beside the device code and never on it, the
# servo loop never on its simulator, the user's estimator never on the evaluation; the
# user header (vkservo/estimator.hpp) is held apart below, with no Vulkan in it.
set(include_rules
  "core=vkservo/core/,Eigen/,sys/"
  "runtime=vkservo/core/,vkservo/runtime/,vulkan/"
  "network=vkservo/core/,vkservo/runtime/,vkservo/network/,vkservo/shaders/,onnx/,google/protobuf/,opencv2/,Eigen/"
  "servo/src=vkservo/core/,vkservo/servo/,opencv2/,Eigen/|vkservo/servo/sim/"
  "servo/sim=vkservo/core/,vkservo/servo/,opencv2/,Eigen/"
  "estimator=vkservo/core/,vkservo/runtime/,vkservo/network/,vkservo/servo/,vkservo/estimator,opencv2/,Eigen/|vkservo/servo/sim/"
  "eval=vkservo/core/,vkservo/runtime/,vkservo/network/,vkservo/servo/,vkservo/estimator,vkservo/eval/,opencv2/,Eigen/")
foreach(rule IN LISTS include_rules)
  string(REGEX REPLACE "=.*" "" library "${rule}")
  string(REGEX REPLACE ".*=" "" lists "${rule}")
  string(REGEX REPLACE "[|].*" "" allowed "${lists}")  # allowed|denied
  set(denied "")
  if(lists MATCHES "[|]")
    string(REGEX REPLACE ".*[|]" "" denied "${lists}")
  endif()
  string(REPLACE "/" "." test_name "${library}")
  add_test(NAME ${test_name}.include_rules COMMAND ${CMAKE_COMMAND} -DDIR=${CMAKE_SOURCE_DIR}/${library}
    -DALLOWED=${allowed} -DDENIED=${denied} -P ${CMAKE_CURRENT_SOURCE_DIR}/include_rules.cmake)
endforeach()
# The rule can fail: a planted header that reaches from core/ up into the runtime is named.
add_test(NAME include_rules.catch_a_breach COMMAND ${CMAKE_COMMAND} -DDIR=${CMAKE_CURRENT_SOURCE_DIR}/fixtures/include_rules
  -DALLOWED=vkservo/core/,Eigen/ -P ${CMAKE_CURRENT_SOURCE_DIR}/include_rules.cmake)
set_tests_properties(include_rules.catch_a_breach PROPERTIES
  PASS_REGULAR_EXPRESSION "reaches_up.hpp: vkservo/runtime/context.hpp")

# The network as the servo loop's estimator (random weights: it need not converge, it must run).
if(TARGET vkservo_cli)
  add_test(NAME cli.servo_network COMMAND vkservo_cli servo --sim --model ${CMAKE_CURRENT_SOURCE_DIR}/fixtures/paper_small.onnx
    --connector A1 --max-iterations 3 --seed 2 --out ${CMAKE_CURRENT_BINARY_DIR}/sim-cli-servo-network)
  set_tests_properties(cli.servo_network PROPERTIES ENVIRONMENT "VKSERVO_VALIDATION=1;VKSERVO_CACHE_DIR=none"
    PASS_REGULAR_EXPRESSION "estimator network.*(converged|diverged): " FAIL_REGULAR_EXPRESSION "validation (error|warning)")
endif()

# The shipped models in the loop with the tilt known (the demo's setting). With the fine
# model they must insert. The coarse model alone does not always insert (docs/evaluation.md),
# so one seed is held to converging within 0.6 mm and 0.6 deg of the goal (the shipped
# coarse model ends 0.25 mm, 0.04 deg off and inserts; the one before it, 0.43 mm, 0.26 deg).
if(TARGET vkservo_cli)
  add_test(NAME cli.servo_shipped_known_tilt COMMAND vkservo_cli servo --sim --model ${CMAKE_SOURCE_DIR}/models/paper-w025.onnx
    --connector A2 --seed 1 --known-tilt --out ${CMAKE_CURRENT_BINARY_DIR}/sim-cli-servo-shipped)
  set_tests_properties(cli.servo_shipped_known_tilt PROPERTIES ENVIRONMENT "VKSERVO_VALIDATION=1;VKSERVO_CACHE_DIR=none"
    PASS_REGULAR_EXPRESSION "tilt known.*converged:.*largest axis errors 0\\.[0-5][0-9]* mm, 0\\.[0-5][0-9]* deg"
    FAIL_REGULAR_EXPRESSION "validation (error|warning)")
  add_test(NAME cli.servo_shipped_fine COMMAND vkservo_cli servo --sim --model ${CMAKE_SOURCE_DIR}/models/paper-w025.onnx
    --fine-model ${CMAKE_SOURCE_DIR}/models/fine-w025.onnx --known-tilt --connector B3 --seed 4
    --out ${CMAKE_CURRENT_BINARY_DIR}/sim-cli-servo-shipped-fine)
  set_tests_properties(cli.servo_shipped_fine PROPERTIES ENVIRONMENT "VKSERVO_VALIDATION=1;VKSERVO_CACHE_DIR=none"
    PASS_REGULAR_EXPRESSION "fine .*tilt known.*converged:.*insertion .*SUCCEEDS" FAIL_REGULAR_EXPRESSION "validation (error|warning)")
  # A hard case (30% of the connector in view, 84 mm away): the wide model brings it in.
  add_test(NAME cli.servo_shipped_wide_hard_case COMMAND vkservo_cli servo --sim --model ${CMAKE_SOURCE_DIR}/models/paper-w025.onnx
    --wide-model ${CMAKE_SOURCE_DIR}/models/wide-w025.onnx --fine-model ${CMAKE_SOURCE_DIR}/models/fine-w025.onnx --known-tilt
    --connector A1 --start-visible 0.3 --seed 2 --max-iterations 100 --out ${CMAKE_CURRENT_BINARY_DIR}/sim-cli-servo-shipped-wide)
  set_tests_properties(cli.servo_shipped_wide_hard_case PROPERTIES ENVIRONMENT "VKSERVO_VALIDATION=1;VKSERVO_CACHE_DIR=none"
    PASS_REGULAR_EXPRESSION "wide .*tilt known.*  wide\n.*  coarse\n.*  fine .*converged:.*insertion .*SUCCEEDS" FAIL_REGULAR_EXPRESSION "validation (error|warning)")
  add_test(NAME cli.servo_fine_model_needs_known_tilt COMMAND vkservo_cli servo --sim --model ${CMAKE_SOURCE_DIR}/models/paper-w025.onnx
    --fine-model ${CMAKE_SOURCE_DIR}/models/fine-w025.onnx --out ${CMAKE_CURRENT_BINARY_DIR}/sim-cli-servo-fine)
  set_tests_properties(cli.servo_fine_model_needs_known_tilt PROPERTIES PASS_REGULAR_EXPRESSION "--fine-model needs --known-tilt")
endif()

# The evaluation end to end on a tiny dataset with the fixture model (random weights).
if(TARGET vkservo_cli)
  set(eval_dir ${CMAKE_CURRENT_BINARY_DIR}/eval-cli)
  add_test(NAME cli.eval COMMAND sh -c "rm -rf '${eval_dir}' && '$<TARGET_FILE:vkservo_cli>' dataset --out '${eval_dir}/data/B1' --connector B1 --count 20 --seed 3 > /dev/null 2>&1 && '$<TARGET_FILE:vkservo_cli>' eval --model '${CMAKE_CURRENT_SOURCE_DIR}/fixtures/paper_small.onnx' --data '${eval_dir}/data' --connectors B1 --pairs 4 --trials 1 --known-tilt --wide-model '${CMAKE_CURRENT_SOURCE_DIR}/fixtures/paper_small.onnx' --hard-connector B1 --hard-tests 1 --out '${eval_dir}/out'")
  set_tests_properties(cli.eval PROPERTIES ENVIRONMENT "VKSERVO_VALIDATION=1;VKSERVO_CACHE_DIR=none"
    PASS_REGULAR_EXPRESSION "B1 .* 4\n.*both orders of each pair.*tilt known [(]roll.*one-shot forecast .*training +today .*training +for 50% by table +[0-9.]+ +50.0%.*insertion trials.*the wide model .*paper_small.onnx for far starts.*known tilt.*hard cases [(]B1.* 30% .*hard_cases.csv" FAIL_REGULAR_EXPRESSION "validation (error|warning)")
  # A model whose first convolution strides 2^31 (or 100000): refused whole, naming the layer,
  # before the tuner runs (the tuner crashed or ran for minutes on it; CLI commands tune on
  # first use). Made by onnx from the fixture; the test's timeout is the old hang's bound.
  set(hostile ${CMAKE_CURRENT_BINARY_DIR}/hostile-strides.onnx)
  add_test(NAME cli.info_refuses_hostile_strides_before_tuning COMMAND sh -c "/usr/bin/python3 -c \"import onnx; \
m = onnx.load('${CMAKE_CURRENT_SOURCE_DIR}/fixtures/paper_small.onnx'); \
[a.ints.__setitem__(slice(None), [2147483647, 2147483647]) for n in m.graph.node if n.op_type == 'Conv' and '/arm.0' in n.name \
 for a in n.attribute if a.name == 'strides']; onnx.save(m, '${hostile}')\" && '$<TARGET_FILE:vkservo_cli>' info --model '${hostile}'; echo status=$?")
  set_tests_properties(cli.info_refuses_hostile_strides_before_tuning PROPERTIES TIMEOUT 60
    ENVIRONMENT "VKSERVO_CACHE_DIR=${CMAKE_CURRENT_BINARY_DIR}/hostile-cache;VKSERVO_TUNE=measure"
    PASS_REGULAR_EXPRESSION "arm.3/MaxPool .MaxPool2d.: window 3x3 does not fit the input.*status=1" FAIL_REGULAR_EXPRESSION "tuning kernels")
  # A negative count is named in words (CLI11's own check printed DBL_MAX in 300 digits).
  add_test(NAME cli.negative_count_is_named COMMAND vkservo_cli eval --model paper-w025 --data ${CMAKE_CURRENT_SOURCE_DIR}/fixtures --trials -3)
  set_tests_properties(cli.negative_count_is_named PROPERTIES PASS_REGULAR_EXPRESSION "--trials: -3 is negative: a count must be 0 or more"
    FAIL_REGULAR_EXPRESSION "1797693")
  # The insertion judges: the shell model's fit on Table I cell by cell and its validation
  # on the paper's rates; one offset judged by both (0.3 mm: the table at 0.3 mm / 0 deg
  # inserts; 0.7 mm: neither).
  add_test(NAME cli.judge COMMAND vkservo_cli judge --draws 2000)
  set_tests_properties(cli.judge PROPERTIES PASS_REGULAR_EXPRESSION
    "cells reproduced: (7[6-9]|80) of 80.*normal per axis.*M8 +A2 +24/25.*held out.*M8 overall.*laplace per axis")
  add_test(NAME cli.judge_offset COMMAND vkservo_cli judge --offset 0.3,0,0,0,0,0)
  set_tests_properties(cli.judge_offset PROPERTIES PASS_REGULAR_EXPRESSION "Table I [(]strict bound[)]: inserts\nshell model: inserts")
  add_test(NAME cli.judge_offset_fails COMMAND vkservo_cli judge --offset 0.7,0.7,0,0,0,0)
  set_tests_properties(cli.judge_offset_fails PROPERTIES PASS_REGULAR_EXPRESSION "Table I [(]strict bound[)]: fails\nshell model: fails [(]first failure: (rim_landing|jamming)")
  # --pairs 0: no single shot, said so (a table of n = 1 would be one identical pair).
  set(eval_pairs0_dir ${CMAKE_CURRENT_BINARY_DIR}/eval-cli-pairs0)
  add_test(NAME cli.eval_pairs_0_runs_no_single_shot COMMAND sh -c "rm -rf '${eval_pairs0_dir}' && '$<TARGET_FILE:vkservo_cli>' dataset --out '${eval_pairs0_dir}/data/B1' --connector B1 --count 20 --seed 3 > /dev/null 2>&1 && '$<TARGET_FILE:vkservo_cli>' eval --model '${CMAKE_CURRENT_SOURCE_DIR}/fixtures/paper_small.onnx' --data '${eval_pairs0_dir}/data' --connectors B1 --pairs 0 --trials 0 --hard-tests 0")
  set_tests_properties(cli.eval_pairs_0_runs_no_single_shot PROPERTIES ENVIRONMENT "VKSERVO_CACHE_DIR=none;VKSERVO_TUNE=off"
    PASS_REGULAR_EXPRESSION "single shot: not run [(]--pairs 0[)]\n\ninsertion trials" FAIL_REGULAR_EXPRESSION "e_roll")
  # --robustness N: the one-shot table per condition, and robustness.csv.
  set(eval_robust_dir ${CMAKE_CURRENT_BINARY_DIR}/eval-robustness-cli)
  add_test(NAME cli.eval_robustness COMMAND sh -c "rm -rf '${eval_robust_dir}' && '$<TARGET_FILE:vkservo_cli>' dataset --out '${eval_robust_dir}/data/B1' --connector B1 --count 20 --seed 3 > /dev/null 2>&1 && '$<TARGET_FILE:vkservo_cli>' eval --model '${CMAKE_CURRENT_SOURCE_DIR}/fixtures/paper_small.onnx' --data '${eval_robust_dir}/data' --connectors B1 --pairs 0 --trials 0 --hard-tests 0 --robustness 2 --out '${eval_robust_dir}/out' && wc -l < '${eval_robust_dir}/out/robustness.csv'")
  set_tests_properties(cli.eval_robustness PROPERTIES ENVIRONMENT "VKSERVO_CACHE_DIR=none;VKSERVO_TUNE=off"
    PASS_REGULAR_EXPRESSION "insertion trials: not run.*robustness .*even light .* 2\n.*occlusion 30% .*connector 22 mm off its place.*robustness.csv.*\n17\n")
  add_test(NAME cli.eval_wide_model_needs_known_tilt COMMAND vkservo_cli eval --model ${CMAKE_CURRENT_SOURCE_DIR}/fixtures/paper_small.onnx
    --wide-model ${CMAKE_CURRENT_SOURCE_DIR}/fixtures/paper_small.onnx --data ${CMAKE_CURRENT_SOURCE_DIR}/fixtures)
  set_tests_properties(cli.eval_wide_model_needs_known_tilt PROPERTIES PASS_REGULAR_EXPRESSION "take part in the known-tilt trials: add --known-tilt")
  # A connector whose dataset has no test samples (5 images: none held out) is refused by
  # name with exit status 1 (it was a SEGV), and no --out directory is made.
  set(empty_dir ${CMAKE_CURRENT_BINARY_DIR}/eval-no-test)
  add_test(NAME cli.eval_connector_without_test_samples COMMAND sh -c "rm -rf '${empty_dir}' && '$<TARGET_FILE:vkservo_cli>' dataset --out '${empty_dir}/data/A1' --connector A1 --count 5 > /dev/null 2>&1; '$<TARGET_FILE:vkservo_cli>' eval --model '${CMAKE_CURRENT_SOURCE_DIR}/fixtures/paper_small.onnx' --data '${empty_dir}/data' --connectors A1 --out '${empty_dir}/out'; echo \"exit=$?\"; [ -e '${empty_dir}/out' ] || echo nothing-written")
  set_tests_properties(cli.eval_connector_without_test_samples PROPERTIES ENVIRONMENT "VKSERVO_CACHE_DIR=none"
    PASS_REGULAR_EXPRESSION "A1/labels.csv: no test samples .split 'test'. for connector A1.*exit=1.*nothing-written")
endif()

# `vkservo track` on a video the simulator writes along a trajectory (render --to-pose):
# a JSON line per frame with the target pose (from --poses), an annotated video and strip.
if(TARGET vkservo_cli)
  set(track_dir ${CMAKE_CURRENT_BINARY_DIR}/cli-track)
  add_test(NAME cli.track_simulated_video COMMAND sh -c "rm -rf '${track_dir}' && mkdir -p '${track_dir}' && cd '${track_dir}' && \
'$<TARGET_FILE:vkservo_cli>' render --connector B2 --pose 0,0,0,0,0,0 --out ref.png > /dev/null && \
'$<TARGET_FILE:vkservo_cli>' render --connector B2 --pose 3,-2,4,1,-1,3 --to-pose 0,0,0,0,0,0 --frames 6 --out traj.avi --poses poses.csv && \
'$<TARGET_FILE:vkservo_cli>' track --model paper-w025.onnx --reference ref.png --input traj.avi --poses poses.csv --out annotated.avi > frames.jsonl && \
'$<TARGET_FILE:vkservo_cli>' track --model paper-w025.onnx --reference ref.png --input traj.avi --max-frames 3 --out strip.png | grep -c '\"frame\"' && \
echo lines=$(grep -c '\"target\"' frames.jsonl) && ls annotated.avi strip.png && tail -1 frames.jsonl")
  set_tests_properties(cli.track_simulated_video PROPERTIES TIMEOUT 120 ENVIRONMENT "VKSERVO_VALIDATION=1;VKSERVO_CACHE_DIR=none"
    PASS_REGULAR_EXPRESSION "wrote traj.avi .6 frames at 10 fps. and poses.csv.*\n3\nlines=6\nannotated.avi\nstrip.png\n[{]\"frame\": 5, \"delta\": [{]\"translation_mm\": .*\"target\": .*\"device_ms\": [0-9.]+, \"total_ms\": [0-9.]+[}]"
    FAIL_REGULAR_EXPRESSION "validation (error|warning)")
  vkservo_cli_refuses(cli.track_refuses_a_missing_input "video source .*no-such-video.avi: no such file, camera or folder"
    track --model ${CMAKE_CURRENT_SOURCE_DIR}/fixtures/paper_small.onnx --reference ${CMAKE_CURRENT_SOURCE_DIR}/fixtures/scene_ref.png
    --input ${CMAKE_CURRENT_BINARY_DIR}/no-such-video.avi)
  vkservo_cli_refuses(cli.track_refuses_an_mp4_out "--out x.mp4: an annotated video ..avi. or strip ..png."
    track --model ${CMAKE_CURRENT_SOURCE_DIR}/fixtures/paper_small.onnx --reference ${CMAKE_CURRENT_SOURCE_DIR}/fixtures/scene_ref.png
    --input ${CMAKE_CURRENT_SOURCE_DIR}/fixtures --out x.mp4)
endif()

# The example a robot's code starts from, on the simulated trajectory's frames (a
# recording: the frames do not follow the printing robot's moves, so it need not converge).
if(TARGET servo_your_robot AND TARGET vkservo_cli)
  add_test(NAME example.servo_your_robot COMMAND sh -c "'$<TARGET_FILE:servo_your_robot>' '${track_dir}/traj.avi' '${track_dir}/ref.png'; echo status=$?")
  set_tests_properties(example.servo_your_robot PROPERTIES DEPENDS cli.track_simulated_video TIMEOUT 120
    ENVIRONMENT "VKSERVO_CACHE_DIR=none" PASS_REGULAR_EXPRESSION "image 0: step .*move_to .* mm.*(converged|diverged|not converged): .*status=[01]")
endif()

# The Python module's tests (pytest with Debian's /usr/bin/python3), where it is built.
if(TARGET vkservo_python AND TARGET vkservo_cli)
  add_test(NAME python.pytest COMMAND ${VKSERVO_PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_SOURCE_DIR}/python/tests)
  set_tests_properties(python.pytest PROPERTIES TIMEOUT 300 LABELS device
    ENVIRONMENT "PYTHONPATH=$<TARGET_FILE_DIR:vkservo_python>;VKSERVO_CLI=$<TARGET_FILE:vkservo_cli>;VKSERVO_VALIDATION=1;VKSERVO_CACHE_DIR=none;VKSERVO_MODEL_DIR="
    FAIL_REGULAR_EXPRESSION "validation (error|warning)")  # pytest's exit status says the rest
  # `pip install ./python` into a fresh virtual environment, then the README's Python block
  # run there (the module built in this tree: VKSERVO_BUILD_DIR).
  add_test(NAME python.pip_install_into_a_venv COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/python_install_test.sh
    ${CMAKE_BINARY_DIR} ${CMAKE_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/python-install)
  set_tests_properties(python.pip_install_into_a_venv PROPERTIES TIMEOUT 300 LABELS device RESOURCE_LOCK python_module
    ENVIRONMENT "VKSERVO_CACHE_DIR=none" PASS_REGULAR_EXPRESSION "README's Python block ran with .*python-install/venv/")
endif()

# The ROS node with real ROS parts (roscore, a bag, rosbag play, the simulated arm in a
# closed loop), where the node is built (Debian's ROS packages: scripts/setup.sh).
if(TARGET vkservo_node AND TARGET vkservo_cli)
  add_test(NAME ros.node_on_a_bag_and_in_a_closed_loop COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/ros_node_test.py
    $<TARGET_FILE:vkservo_node> $<TARGET_FILE:vkservo_sim_robot> $<TARGET_FILE:vkservo_cli> ${CMAKE_CURRENT_BINARY_DIR}/ros-test)
  set_tests_properties(ros.node_on_a_bag_and_in_a_closed_loop PROPERTIES TIMEOUT 400 RESOURCE_LOCK ros
    PASS_REGULAR_EXPRESSION "ros_node_test: all passed")
endif()

# Every relative link and anchor of README.md, docs/ and models/ resolves, and every figure
# of the README's results table is in the page its row links to; the check fails on a
# planted broken link, a missing anchor and a stale figure.
add_test(NAME readme.docs_check COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/docs_check.py ${CMAKE_SOURCE_DIR})
add_test(NAME readme.docs_check_catches_breaks COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/docs_check.py
  ${CMAKE_CURRENT_SOURCE_DIR}/fixtures/docs_check ${CMAKE_CURRENT_SOURCE_DIR}/fixtures/docs_check/README.md)
set_tests_properties(readme.docs_check_catches_breaks PROPERTIES WILL_FAIL FALSE PASS_REGULAR_EXPRESSION
  "missing.md: no such file.*no heading '#nowhere'.*figure 0.42 of row.*3 problems")

# The README's C++ block is part of the consumer that the install test compiles and runs;
# the check fails on a README line the consumer lacks (the planted one below).
add_test(NAME readme.cpp_snippet COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/readme_snippet.py ${CMAKE_SOURCE_DIR}/README.md
  tests/consumer/main.cpp ${CMAKE_CURRENT_SOURCE_DIR}/consumer/main.cpp)
add_test(NAME readme.cpp_snippet_catches_a_stale_line COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/readme_snippet.py
  ${CMAKE_CURRENT_SOURCE_DIR}/fixtures/stale_readme.md tests/consumer/main.cpp ${CMAKE_CURRENT_SOURCE_DIR}/consumer/main.cpp)
set_tests_properties(readme.cpp_snippet_catches_a_stale_line PROPERTIES
  PASS_REGULAR_EXPRESSION "does not .in this order.: estimator.estimate_old.cv::imread.argv.3...;")

# The training tools' package (tools/vkservo_train/) under pytest with Debian's Python, run
# in tools/ so that `python3 -m pytest` has the package on its path (no sys.path edits).
add_test(NAME tools.pytest COMMAND /usr/bin/python3 -m pytest -q -p no:cacheprovider
  ${CMAKE_CURRENT_SOURCE_DIR}/train_dataset_test.py ${CMAKE_CURRENT_SOURCE_DIR}/train_loss_test.py
  ${CMAKE_CURRENT_SOURCE_DIR}/widen_test.py ${CMAKE_CURRENT_SOURCE_DIR}/learning_curve_test.py
  ${CMAKE_CURRENT_SOURCE_DIR}/tools_package_test.py ${CMAKE_CURRENT_SOURCE_DIR}/train_distributed_test.py
  WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}/tools)
set_tests_properties(tools.pytest PROPERTIES TIMEOUT 300)

# The Python style (.flake8; python3-flake8 from scripts/setup.sh) of the tools, benchmark
# and test scripts.
add_test(NAME style.flake8 COMMAND /usr/bin/python3 -m flake8 tools bench tests python WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})

# Every tracked C++ file is as .clang-format lays it out (clang-format 14, scripts/setup.sh);
# `git ls-files '*.cpp' '*.hpp' | xargs clang-format -i` applies it.
find_program(CLANG_FORMAT clang-format)
if(NOT CLANG_FORMAT)
  add_test(NAME style.clang_format COMMAND sh -c "echo 'clang-format not found: run scripts/setup.sh'; exit 1")
elseif(EXISTS ${CMAKE_SOURCE_DIR}/.git)  # a source tree outside git has nothing to list
  add_test(NAME style.clang_format COMMAND sh -c "git ls-files '*.cpp' '*.hpp' | xargs '${CLANG_FORMAT}' --dry-run --Werror"
    WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
endif()

# Every vkservo command in the README's and the docs' shell blocks parses: the subcommand
# exists and has each flag named; the scripts they run exist. The stale fixture shows a
# flag, a subcommand and a script that went away are each caught.
add_test(NAME readme.commands COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/readme_commands.py ${CMAKE_SOURCE_DIR}/README.md
  $<TARGET_FILE:vkservo_cli> ${CMAKE_SOURCE_DIR} ${CMAKE_SOURCE_DIR}/docs/evaluation.md ${CMAKE_SOURCE_DIR}/docs/benchmarks.md
  ${CMAKE_SOURCE_DIR}/docs/reference.md ${CMAKE_SOURCE_DIR}/docs/servo.md ${CMAKE_SOURCE_DIR}/docs/testing.md
  ${CMAKE_SOURCE_DIR}/docs/training.md ${CMAKE_SOURCE_DIR}/docs/ros.md
  ${CMAKE_SOURCE_DIR}/docs/reliability.md ${CMAKE_SOURCE_DIR}/models/paper-w025.md ${CMAKE_SOURCE_DIR}/models/fine-w025.md
  ${CMAKE_SOURCE_DIR}/models/wide-w025.md)
add_test(NAME readme.commands_catches_stale_ones COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/readme_commands.py
  ${CMAKE_CURRENT_SOURCE_DIR}/fixtures/stale_commands.md $<TARGET_FILE:vkservo_cli> ${CMAKE_SOURCE_DIR})
set_tests_properties(readme.commands_catches_stale_ones PROPERTIES PASS_REGULAR_EXPRESSION
  "has no option --no-such-flag.*vkservo calibrate. is not a subcommand.*runs scripts/no_such_script.sh, which is not")

# find_package(vkservo) as a user's project does it: the build installed into a fresh
# prefix, a consumer configured, built and run against it (the shipped model, two
# images), and the installed tool run elsewhere with the shipped model by name. Not in a
# sanitizer build, whose static libraries need the sanitizer runtimes to link.
if(NOT VKSERVO_SANITIZE AND NOT VKSERVO_FUZZ)
add_test(NAME install.consumer_finds_and_runs_vkservo COMMAND ${CMAKE_COMMAND} -DBUILD=${CMAKE_BINARY_DIR}
  -DSOURCE=${CMAKE_CURRENT_SOURCE_DIR}/consumer -DWORK=${CMAKE_CURRENT_BINARY_DIR}/install-consumer
  -DMODEL=paper-w025.onnx -DREFERENCE=${CMAKE_CURRENT_SOURCE_DIR}/fixtures/scene_ref.png
  -DCURRENT=${CMAKE_CURRENT_SOURCE_DIR}/fixtures/scene_cur.png -P ${CMAKE_CURRENT_SOURCE_DIR}/install_consumer_test.cmake)
set_tests_properties(install.consumer_finds_and_runs_vkservo PROPERTIES TIMEOUT 300
  ENVIRONMENT "VKSERVO_CACHE_DIR=none;VKSERVO_MODEL_DIR="
  PASS_REGULAR_EXPRESSION "consumer: translation_mm [-0-9.e]+ [-0-9.e]+ [-0-9.e]+ on .* ms.*installed vkservo: [^\n]*install-consumer/prefix/share/vkservo/models/paper-w025.onnx: architecture paper")
# The same consumer with vkservo as a subdirectory: configured (building it would compile
# the whole library again, minutes here); the tests, bench and CLI stay out of it.
add_test(NAME install.consumer_add_subdirectory_configures COMMAND sh -c "rm -rf '${CMAKE_CURRENT_BINARY_DIR}/subdir-consumer' && \
'${CMAKE_COMMAND}' -S '${CMAKE_CURRENT_SOURCE_DIR}/consumer' -B '${CMAKE_CURRENT_BINARY_DIR}/subdir-consumer' \
-DVKSERVO_SOURCE_DIR='${CMAKE_SOURCE_DIR}' > /dev/null && \
'${CMAKE_COMMAND}' --build '${CMAKE_CURRENT_BINARY_DIR}/subdir-consumer' --target help | grep -cE 'vkservo_cli|_tests|vkservo_bench' ; \
grep -E '^VKSERVO_BUILD_(TESTS|APPS|BENCH)' '${CMAKE_CURRENT_BINARY_DIR}/subdir-consumer/CMakeCache.txt' | tr '\\n' ' '")
set_tests_properties(install.consumer_add_subdirectory_configures PROPERTIES TIMEOUT 120
  PASS_REGULAR_EXPRESSION "^0\nVKSERVO_BUILD_APPS:BOOL=OFF VKSERVO_BUILD_BENCH:BOOL=OFF VKSERVO_BUILD_TESTS:BOOL=OFF")
endif()

# Commands refuse to write over an output directory: every CLI test starts without the
# ones they make (a rerun of the suite included).
add_test(NAME cli.clean_outputs COMMAND sh -c "rm -rf '${CMAKE_CURRENT_BINARY_DIR}'/sim-cli*")
set_tests_properties(cli.clean_outputs PROPERTIES FIXTURES_SETUP cli_outputs)
get_property(all_tests DIRECTORY PROPERTY TESTS)
foreach(test IN LISTS all_tests)
  if(test MATCHES "^cli\\." AND NOT test STREQUAL "cli.clean_outputs")
    set_tests_properties(${test} PROPERTIES FIXTURES_REQUIRED cli_outputs)
  endif()
endforeach()
