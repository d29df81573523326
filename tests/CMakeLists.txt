# Multi-process and command-line tests. Each multi-process test runs in its own network namespace.
set(T ${CMAKE_CURRENT_SOURCE_DIR})
set(B ${CMAKE_BINARY_DIR}/bin)
set(O ${CMAKE_BINARY_DIR}/test_out)
add_test(NAME integration_square COMMAND bash ${T}/netns.sh bash ${T}/integration_square.sh ${B} ${O}/integration_square)
add_test(NAME lockstep_repeat COMMAND bash ${T}/netns.sh bash ${T}/lockstep_repeat.sh ${B} ${O}/lockstep_repeat)
add_test(NAME slam_live COMMAND bash ${T}/netns.sh bash ${T}/slam_live.sh ${B} ${O}/slam_live ${CMAKE_BINARY_DIR}/gen/python)
add_test(NAME bad_input_bus COMMAND bash ${T}/netns.sh bash ${T}/bad_input_bus.sh ${B} ${O}/bad_input_bus)
add_test(NAME planning_server COMMAND bash ${T}/netns.sh bash ${T}/planning_server.sh ${B} ${O}/planning_server
         ${CMAKE_BINARY_DIR}/gen/python ${MBOT_SHARED_DIR})
add_test(NAME faults_quick COMMAND bash ${T}/netns.sh python3 ${CMAKE_SOURCE_DIR}/scripts/eval_faults.py
         --bin ${B} --world ${CMAKE_SOURCE_DIR}/sim/worlds/simple_room.toml --seeds 1
         --faults drop_all --out ${O}/faults_quick --json ${O}/faults_quick.json)
# Corrupted bytes on every channel: the changed messages dropped by their receivers (their
# trailer), the mission completes, home within 0.05 m, no crash, no stalled lockstep.
add_test(NAME faults_corrupt_quick COMMAND bash ${T}/netns.sh python3 ${CMAKE_SOURCE_DIR}/scripts/eval_faults.py
         --bin ${B} --world ${CMAKE_SOURCE_DIR}/sim/worlds/simple_room.toml --seeds 1
         --faults corrupt --out ${O}/faults_corrupt_quick --json ${O}/faults_corrupt_quick.json)
# Task 2 (the mission process: localize globally, find, pick and deliver a pallet) with 10% of
# every relayed message lost (config/launch/mission_faults.toml): the task succeeds.
add_test(NAME faults_mission_quick COMMAND bash ${T}/netns.sh python3 ${CMAKE_SOURCE_DIR}/scripts/eval_faults.py
         --bin ${B} --task 2 --seeds 1 --faults drop_all --out ${O}/faults_mission_quick
         --json ${O}/faults_mission_quick.json)
# kill -9 mid-mission (config/launch/restarts.toml): the controller, then SLAM, killed once each,
# restarted by the launcher; the robot stops within 0.5 s, SLAM resumes from its checkpoint, the
# mission completes.
add_test(NAME kill_quick COMMAND bash ${T}/netns.sh python3 ${CMAKE_SOURCE_DIR}/scripts/eval_faults.py
         --bin ${B} --world ${CMAKE_SOURCE_DIR}/sim/worlds/simple_room.toml --seeds 1
         --faults kill_controller,kill_slam --kill-window 10,25 --out ${O}/kill_quick
         --json ${O}/kill_quick.json)
add_test(NAME explore_live COMMAND bash ${T}/netns.sh bash ${T}/explore_live.sh ${B} ${O}/explore_live
         ${CMAKE_SOURCE_DIR}/sim/worlds/simple_room.toml)
add_test(NAME forklift_live COMMAND bash ${T}/netns.sh bash ${T}/forklift_live.sh ${B} ${O}/forklift_live
         ${CMAKE_BINARY_DIR}/gen/python ${CMAKE_SOURCE_DIR})
add_test(NAME mission_live COMMAND bash ${T}/netns.sh bash ${T}/mission_live.sh ${B} ${O}/mission_live
         ${CMAKE_BINARY_DIR}/gen/python ${CMAKE_SOURCE_DIR})
add_test(NAME mission_live_explore COMMAND bash ${T}/netns.sh bash ${T}/mission_live_explore.sh ${B}
         ${O}/mission_live_explore ${CMAKE_BINARY_DIR}/gen/python ${CMAKE_SOURCE_DIR})
add_test(NAME lidar_live COMMAND bash ${T}/netns.sh bash ${T}/lidar_live.sh ${B} ${O}/lidar_live
         ${CMAKE_BINARY_DIR}/gen/python)
add_test(NAME board_live COMMAND bash ${T}/netns.sh bash ${T}/board_live.sh ${B} ${O}/board_live
         ${CMAKE_BINARY_DIR}/gen/python velocity)
add_test(NAME board_live_pwm COMMAND bash ${T}/netns.sh bash ${T}/board_live.sh ${B} ${O}/board_live_pwm
         ${CMAKE_BINARY_DIR}/gen/python pwm)
add_test(NAME detect_tags_photos COMMAND bash ${T}/detect_tags.sh ${B} ${O}/detect_tags ${MBOT_SHARED_DIR})
add_test(NAME eval_tags_quick COMMAND bash ${T}/eval_tags_quick.sh ${B} ${O}/eval_tags)
add_test(NAME eval_pick_quick COMMAND ${B}/mbot_eval pick --seeds 1 --distances 0.5 --angles 0 60
         --json ${O}/eval_pick.json)
# A camera missing, appearing, gone and back: pallet_detector --device opens it again each time.
add_test(NAME camera_reconnect COMMAND bash ${T}/camera_reconnect.sh ${B})
add_test(NAME bad_input_cli COMMAND bash ${T}/bad_input_cli.sh ${B})
set_tests_properties(bad_input_cli PROPERTIES ENVIRONMENT "MBOT_SHARED=${MBOT_SHARED_DIR};LCM_DEFAULT_URL=memq://")
add_test(NAME launcher COMMAND bash ${T}/launcher.sh)
add_test(NAME ttl_zero COMMAND bash ${T}/netns.sh bash ${T}/ttl_zero.sh ${B})
add_test(NAME usage_matches_readme COMMAND bash ${T}/usage_matches_readme.sh ${B})
add_test(NAME python_bindings_decode COMMAND python3 ${T}/python_bindings_decode.py ${CMAKE_BINARY_DIR}/gen/python
         ${MBOT_SHARED_DIR}/data/botlab/logs/sweep_drive_square_10mx10m_5cm.log
         ${MBOT_SHARED_DIR}/data/botlab/logs/sweep_convex_10mx10m_5cm.log)
# The browser viewer in headless Chromium (Selenium from Debian's python3-selenium: the system
# python, not another one first on the PATH).
find_program(MBOT_DEBIAN_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH REQUIRED)
add_test(NAME viewer_live COMMAND bash ${T}/netns.sh bash ${T}/viewer_live.sh ${B} ${O}/viewer_live ${MBOT_DEBIAN_PYTHON})
add_test(NAME viewer_log COMMAND bash ${T}/netns.sh bash ${T}/viewer_log.sh ${B} ${O}/viewer_log ${MBOT_SHARED_DIR}
         ${MBOT_DEBIAN_PYTHON})
add_test(NAME viewer_mission COMMAND bash ${T}/netns.sh bash ${T}/viewer_mission.sh ${B} ${O}/viewer_mission
         ${MBOT_DEBIAN_PYTHON})
set_tests_properties(viewer_mission PROPERTIES LABELS "integration" TIMEOUT 900)
add_test(NAME eval_viewer_quick COMMAND bash ${T}/netns.sh ${MBOT_DEBIAN_PYTHON} ${CMAKE_SOURCE_DIR}/scripts/eval_viewer.py
         --bin ${B} --seconds 20 --report-only --out ${O}/eval_viewer --json ${O}/eval_viewer.json)
set_tests_properties(eval_viewer_quick PROPERTIES LABELS "integration" TIMEOUT 300)
# lcm-spy decodes our channels (the Java jar); the Python types live with PyPI's lcm module.
if(TARGET mbot_lcmtypes_jar)
  add_test(NAME spy_decode COMMAND bash ${T}/netns.sh bash ${T}/spy_decode.sh ${B} ${CMAKE_BINARY_DIR}/java
           ${O}/spy_decode ${MBOT_SHARED_DIR})
  set_tests_properties(spy_decode PROPERTIES LABELS "integration" TIMEOUT 300)
endif()
set(MBOT_PYTHON_LCM_DIR ${CMAKE_SOURCE_DIR}/build/python-lcm CACHE PATH "PyPI's lcm module (./mbot setup)")
add_test(NAME python_lcm_live COMMAND bash ${T}/netns.sh bash ${T}/python_lcm_live.sh ${B}
         ${CMAKE_BINARY_DIR}/gen/python ${MBOT_PYTHON_LCM_DIR} ${MBOT_DEBIAN_PYTHON})
set_tests_properties(python_lcm_live PROPERTIES LABELS "integration" TIMEOUT 300 SKIP_RETURN_CODE 77)
# Quick versions of the evaluations: they exit non-zero when a target is missed.
add_test(NAME slam_real_data COMMAND bash ${T}/slam_real_data.sh ${B} ${O}/slam_real_data ${MBOT_SHARED_DIR})
add_test(NAME eval_slam_sim_quick COMMAND ${B}/mbot_eval slam --world ${CMAKE_SOURCE_DIR}/sim/worlds/simple_room.toml
         --seeds 1 --json ${O}/eval_slam.json --png-dir ${O}/eval)
add_test(NAME eval_astar COMMAND ${B}/mbot_eval astar --json ${O}/eval_astar.json)
add_test(NAME eval_movingai_quick COMMAND ${B}/mbot_eval movingai
         --map ${MBOT_SHARED_DIR}/data/movingai/arena.map --scen ${MBOT_SHARED_DIR}/data/movingai/arena.map.scen
         --map ${MBOT_SHARED_DIR}/data/movingai/lak303d.map --scen ${MBOT_SHARED_DIR}/data/movingai/lak303d.map.scen
         --json ${O}/eval_movingai.json)
add_test(NAME eval_explore_quick COMMAND ${B}/mbot_eval explore --world ${CMAKE_SOURCE_DIR}/sim/worlds/simple_room.toml
         --seeds 1 --json ${O}/eval_explore.json --png-dir ${O}/eval)
add_test(NAME eval_step COMMAND ${B}/mbot_eval step --json ${O}/eval_step.json --png-dir ${O}/eval)
add_test(NAME eval_square_slow COMMAND ${B}/mbot_eval square --quick --json ${O}/eval_square.json --png-dir ${O}/eval)
add_test(NAME eval_odometry_drive_square COMMAND ${B}/mbot_eval odometry
         --log ${MBOT_SHARED_DIR}/data/botlab/logs/sweep_drive_square_10mx10m_5cm.log
         --json ${O}/eval_odometry.json --png-dir ${O}/eval)
add_test(NAME eval_tasks_quick COMMAND ${B}/mbot_eval tasks --seeds 1
         --file ${CMAKE_SOURCE_DIR}/config/tasks/task1_room.toml
         --file ${CMAKE_SOURCE_DIR}/config/tasks/task2_deliver.toml --jobs 2
         --json ${O}/eval_tasks.json --png-dir ${O}/eval)
add_test(NAME eval_drift COMMAND ${B}/mbot_eval drift --seeds 3 --json ${O}/eval_drift.json)
set_tests_properties(integration_square lockstep_repeat forklift_live mission_live mission_live_explore lidar_live board_live board_live_pwm detect_tags_photos eval_tags_quick eval_pick_quick slam_live planning_server explore_live bad_input_bus bad_input_cli launcher usage_matches_readme python_bindings_decode eval_step eval_square_slow
                     eval_odometry_drive_square eval_drift eval_tasks_quick slam_real_data eval_slam_sim_quick eval_astar eval_movingai_quick eval_explore_quick faults_quick faults_corrupt_quick faults_mission_quick kill_quick ttl_zero viewer_live viewer_log camera_reconnect PROPERTIES LABELS "integration" TIMEOUT 600)
# Multi-process tests that also run in the ASan + UBSan build (./mbot test: ctest -L "unit|sanitize").
# Not among them (docs/reliability.md): mission_live (slam's global localization takes more than
# the simulator's 10 s lockstep limit for one step in the Debug ASan build), viewer_live and the
# other real-time runs with slam (it cannot keep up with the simulator there), viewer_log (it
# checks the playback speed: at 5x under ASan beside bad_input_cli the log advanced 2.8 s in 1 s
# of wall time, in a fresh-clone CI), the evaluations (Release figures), launcher and
# usage_matches_readme (no C++ of ours under test).
set_tests_properties(integration_square ttl_zero bad_input_cli bad_input_bus planning_server lockstep_repeat
                     lidar_live board_live board_live_pwm
                     PROPERTIES LABELS "integration;sanitize")

# The threaded components under ThreadSanitizer (the MBOT_TSAN build; docs/reliability.md):
# label tsan (./mbot test): the viewer's WebSocket sender thread (its unit tests) and the
# simulator's servo-bus thread (forklift_live: the forklift driver talking to it over a
# pseudo-terminal); label tsan_eval (./mbot tsan, not in ./mbot test: mbot_eval under TSan builds
# for 13 minutes here): the evaluations' worker pool, two explorations of the simple room side by
# side for 20 s of robot time each (with the evaluation's own profiles; --max-time fails them at
# that limit: what is judged is that both ran to the verdict, printed after the pool, and TSan
# said nothing). tsan_quick and tsan_all build what they need.
if(TARGET test_web_server)
  add_test(NAME web_server_threads COMMAND test_web_server)
  set_tests_properties(web_server_threads PROPERTIES LABELS "tsan" TIMEOUT 300)
endif()
set_tests_properties(forklift_live PROPERTIES LABELS "integration;tsan;sanitize")
set_tests_properties(eval_tasks_quick PROPERTIES PROCESSORS 2)
add_test(NAME eval_pool_threads COMMAND ${B}/mbot_eval explore --world ${CMAKE_SOURCE_DIR}/sim/worlds/simple_room.toml
         --seeds 2 --jobs 2 --max-time 20 --png-dir "")
set_tests_properties(eval_pool_threads PROPERTIES LABELS "tsan_eval" PROCESSORS 2 TIMEOUT 900
                     PASS_REGULAR_EXPRESSION "explore: TARGETS MISSED"
                     FAIL_REGULAR_EXPRESSION "ThreadSanitizer")
add_custom_target(tsan_quick)
add_custom_target(tsan_all)
foreach(t test_web_server sim_exe forklift_exe pallet_detector mbot_send)
  add_dependencies(tsan_quick ${t})
endforeach()
add_dependencies(tsan_all tsan_quick mbot_eval)
