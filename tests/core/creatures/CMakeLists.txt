director_add_test(creatures
  SOURCES joint_segment_test.cpp gbody_test.cpp bee_protocol_test.cpp bee_test.cpp animation_test.cpp
          bvh_test.cpp
  DEPENDS director::creatures director::segment director::core nlohmann_json::nlohmann_json)
