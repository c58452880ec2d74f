# core/body/: the 49-DOF body model (issue 6) and the shared vocabulary
# (skeleton.hpp, layout.hpp) the server, clients and segmenter use.
director_add_library(body
  SOURCES skeleton.cpp layout.cpp
          geometry.cpp inputs.cpp dimensions.cpp joint_angles.cpp kinematics.cpp ranges.cpp
          glove.cpp eye.cpp text.cpp yaml_read.cpp rig.cpp calibration.cpp filters.cpp figure.cpp
          body_model.cpp derivatives.cpp calibration_procedures.cpp
  DEPENDS director::core Eigen3::Eigen yaml-cpp)
