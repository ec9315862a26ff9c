# fcs_bridge's dashboard in a real browser (label dds: the realtime set flies, in a network
# namespace of its own on its own domain, so it runs in parallel with the others): Debian's
# chromium headless, driven by playwright-core, which npm ci installs from package-lock.json
# into the build directory.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME dashboard_browser
         COMMAND ${FCS_PRIVATE_SHM} ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_dashboard.py
                 --bin-dir ${CMAKE_BINARY_DIR}/nodes --work-dir ${CMAKE_CURRENT_BINARY_DIR})
# Chromium and a realtime set fill both cores: never beside the bridge's client flights
# (tests/bridge), which it starves of CPU (seen: the page's nodes LOST after the reconnect).
set_tests_properties(dashboard_browser PROPERTIES LABELS "dds;dashboard" TIMEOUT 300 RESOURCE_LOCK live_view_clients)
