director_add_test(motion
  SOURCES script_test.cpp forward_model_test.cpp roundtrip_test.cpp calibration_test.cpp
  DEPENDS director::motion director::body director::fob_driver director::eye_driver)
