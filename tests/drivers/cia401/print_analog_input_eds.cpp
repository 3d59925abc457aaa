// Prints the EDS of the emulated CiA 401 module for its default parameters:
//   build/bin/cia401_print_eds > drivers/cia401/analog_input.eds
#include <iostream>

#include "drivers/cia401/analog_input_od.hpp"

int main() {
  std::cout << hil::cia401::generate_analog_input_eds();
  return 0;
}
