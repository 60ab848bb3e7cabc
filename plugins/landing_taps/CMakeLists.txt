# Tap codecs for the landing messages (landing/include/landing/messages.hpp):
# how each travels on a DDS tap, in ROS 2 layouts where one fits
# (landing/msg/). A plugin of codecs only; graphs need not name it.
alight_add_idl(landing_idl ROOT ${PROJECT_SOURCE_DIR}/landing/msg
               PACKAGES geometry_msgs sensor_msgs landing_msgs
               INCLUDE_ROOTS ${ALIGHT_FRAMEWORK_MSG_DIR} LINK alight_framework_idl)
set(types geometry_msgs/msg/PoseWithCovarianceStamped sensor_msgs/msg/Imu sensor_msgs/msg/Image)
foreach(t NavState PtuState PtuCommand ExposureCommand ControlCommand LandingStatus PadDetection VehicleTruth)
  list(APPEND types landing_msgs/msg/${t})
endforeach()
alight_idl_schemas(OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/landing_schemas.cpp FUNCTION landing_schema
                   ROOTS ${PROJECT_SOURCE_DIR}/landing/msg ${ALIGHT_FRAMEWORK_MSG_DIR} TYPES ${types})
add_library(landing_tap_codecs STATIC landing_codecs.cpp ${CMAKE_CURRENT_BINARY_DIR}/landing_schemas.cpp)
set_target_properties(landing_tap_codecs PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(landing_tap_codecs PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(landing_tap_codecs PUBLIC landing_core landing_idl)
alight_add_plugin(landing_taps SOURCES landing_taps.cpp LIBS landing_tap_codecs)
