# hil_error: the project's one exception root (hil::Error) and its
# std::error_code category of failure kinds. Lowest layer: links nothing.
add_library(hil_error error.cpp)
hil_library_includes(hil_error drivers/error)
add_library(hil::error ALIAS hil_error)
