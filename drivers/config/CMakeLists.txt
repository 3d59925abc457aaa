# hil::config: the strict TOML section reader (toml_section.hpp) and the
# document loader (toml_file.hpp) every program reading a scenario uses.
# Header-only: each user instantiates it with its own exception type.
add_library(hil_config INTERFACE)
hil_library_includes(hil_config drivers/config)
target_link_libraries(hil_config INTERFACE tomlplusplus::tomlplusplus Eigen3::Eigen)
target_compile_features(hil_config INTERFACE cxx_std_20)
add_library(hil::config ALIAS hil_config)
