# hil_process: child programs (fork/exec, pipes, exit status) and shell
# quoting; shared by the runner and the vcan tests. Not for the cycle.
add_library(hil_process child_process.cpp shell_quote.cpp)
hil_library_includes(hil_process drivers/process)
add_library(hil::process ALIAS hil_process)
