# hil_ati: see drivers/CMakeLists.txt
