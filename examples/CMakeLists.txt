# Worked examples of the user's own estimator (docs/external_estimators.md): the standard
# algorithm as a program spoken to over a pipe, and as a plug-in with the C ABI. The Python one
# (python/standard.py) needs no build.
add_executable(standard_pipe cpp/standard_pipe.cpp)
add_library(standard_plugin MODULE cpp/standard_plugin.cpp)
target_include_directories(standard_plugin PRIVATE ${PROJECT_SOURCE_DIR})
set_target_properties(standard_plugin PROPERTIES PREFIX "")
