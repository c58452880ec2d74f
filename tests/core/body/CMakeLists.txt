director_add_test(body
  SOURCES appendix_c_test.cpp geometry_test.cpp filters_test.cpp files_test.cpp figure_test.cpp
  DEPENDS director::body)
