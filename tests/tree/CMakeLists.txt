# The source tree's conventions (cmake/check_source_tree.cmake), as a unit test.
add_test(NAME SourceTree.EveryFileSaysWhatItIsForAndStaysSmall
         COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                 -P ${PROJECT_SOURCE_DIR}/cmake/check_source_tree.cmake)
set_tests_properties(SourceTree.EveryFileSaysWhatItIsForAndStaysSmall PROPERTIES LABELS unit)
