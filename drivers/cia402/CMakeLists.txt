# hil_cia402: see drivers/CMakeLists.txt
