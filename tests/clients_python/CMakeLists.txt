add_test(NAME plot_adjustment
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/plot_adjustment_test.sh $<TARGET_FILE:sorter-sim> ${PROJECT_SOURCE_DIR})
set_tests_properties(plot_adjustment PROPERTIES TIMEOUT 120)

add_test(NAME plot_transport
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/plot_transport_test.sh $<TARGET_FILE:sorter-sim> ${PROJECT_SOURCE_DIR})
set_tests_properties(plot_transport PROPERTIES TIMEOUT 300)
