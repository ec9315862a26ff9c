# Static checks of the Docker deployment (docker/): no Docker engine needed, quick.
#  - test_compose_generated.py: docker/compose.yaml equals `fcs_launch compose --set sim`
#    (and docker/compose.secure.yaml the same with --secure);
#  - fcs_docker_compose_check parses both with yaml-cpp and checks the services, the shared
#    namespaces, the plant's --expect, the profiles and the secure override;
#  - test_docker_static.py checks docker/Dockerfile and its ignore file (Python
#    standard library), and that every check of both can fail: it mutates copies
#    and expects each mutation to be caught.
find_package(yaml-cpp REQUIRED)
find_package(Python3 REQUIRED COMPONENTS Interpreter)

add_executable(fcs_docker_compose_check compose_check.cpp)
target_link_libraries(fcs_docker_compose_check PRIVATE yaml-cpp)

add_test(NAME docker_compose_static
         COMMAND fcs_docker_compose_check --repo ${PROJECT_SOURCE_DIR})
add_test(NAME docker_static
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_docker_static.py
                 --repo ${PROJECT_SOURCE_DIR} --compose-check $<TARGET_FILE:fcs_docker_compose_check>)
set_tests_properties(docker_compose_static docker_static PROPERTIES LABELS "unit" TIMEOUT 60)

# docker/compose.yaml is generated (fcs_launch compose --set sim): it must equal the
# generator's output byte for byte; on a difference the test prints the diff and the
# command that regenerates it.
if(TARGET fcs_launch)
  add_test(NAME docker_compose_generated
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_compose_generated.py
                   --repo ${PROJECT_SOURCE_DIR} --launch $<TARGET_FILE:fcs_launch>)
  set_tests_properties(docker_compose_generated PROPERTIES LABELS "unit" TIMEOUT 60)
endif()

# docker/ on a real engine (test_docker_engine.py, label "docker"): a private dockerd, the
# base image from debootstrap (cached in FCS_CACHE_DIR, default ~/.cache/fcs/docker), the
# runtime image from this build's install tree (nothing compiled in Docker), then the compose
# set in lockstep (bit-identical to fcs_sim), realtime (200 Hz +- 1 %) and secure. Serial: the
# realtime flight holds the machine to a schedule. Exit 77 (Skipped, saying why): dockerd cannot
# start here (not root, no docker.io), and only the static checks above ran.
if(TARGET fcs_launch AND TARGET fcs_sim)
  add_test(NAME docker_engine
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_docker_engine.py
                   --repo ${PROJECT_SOURCE_DIR} --build-dir ${CMAKE_BINARY_DIR} --fcs-sim $<TARGET_FILE:fcs_sim>)
  set_tests_properties(docker_engine PROPERTIES LABELS "docker" TIMEOUT 1500 RUN_SERIAL TRUE SKIP_RETURN_CODE 77)
endif()
