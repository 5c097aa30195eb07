add_library(contactcal_experiments src/integrator.cpp src/impact.cpp src/protocol_support.cpp src/indent.cpp
            src/pull_off.cpp src/friction_loop.cpp src/rolling.cpp src/rail.cpp src/sinter.cpp)
target_include_directories(contactcal_experiments PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(contactcal_experiments PUBLIC contactcal_contact)
# Every protocol includes the integrator (Eigen, the contact model): parsed once.
target_precompile_headers(contactcal_experiments PRIVATE <contactcal/experiments/integrator.h>)
