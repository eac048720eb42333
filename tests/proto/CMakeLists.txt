# buf lint and buf breaking on proto/ (scripts/lint_proto.sh), and proof that the breaking
# check refuses a renumbered field.
add_test(NAME proto_lint COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/breaking_check_test.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(proto_lint PROPERTIES TIMEOUT 120)
