# hil_canopen: see drivers/CMakeLists.txt
