# The convergence run kind: the table's arithmetic, and each subject's observed orders
# (2D flights, a 3D ejection, collisions: about 2 s together, so no physics label).
add_executable(convergence_order_tests observed_order_test.cc)
target_link_libraries(convergence_order_tests PRIVATE sorter_convergence GTest::gtest_main)
gtest_discover_tests(convergence_order_tests DISCOVERY_TIMEOUT 30)

add_executable(convergence_tests convergence_test.cc)
target_link_libraries(convergence_tests PRIVATE sorter_convergence GTest::gtest_main)
gtest_discover_tests(convergence_tests DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 300)
