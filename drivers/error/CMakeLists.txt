# hil_error: the project's one exception root (hil::Error) and its
# std::error_code category of failure kinds. Lowest layer: links nothing.
add_library(hil_error error.cpp)
target_include_directories(hil_error PUBLIC ${PROJECT_SOURCE_DIR})
add_library(hil::error ALIAS hil_error)
