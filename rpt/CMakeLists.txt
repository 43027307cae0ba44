# rpt: rate process theory (Eyring) friction and creep-slip laws. No third-party dependency.
add_library(creepdem_rpt INTERFACE)
target_include_directories(creepdem_rpt INTERFACE ${PROJECT_SOURCE_DIR})
add_library(creepdem::rpt ALIAS creepdem_rpt)
