// can-decode: names every frame of the cell's bus in candump output and
// shows it in SI units; optionally the bus load of the recorded cycles; or
// prints the cell's DBC file.
#include <cstdio>
#include <fstream>
#include <iostream>
#include <string>

#include <CLI/CLI.hpp>

#include "tools/can-decode/bus_load_report.hpp"
#include "tools/can-decode/cell_bus.hpp"
#include "tools/can-decode/cell_dbc.hpp"
#include "tools/can-decode/frame_decoder.hpp"
#include "tools/can-decode/log_decoder.hpp"

int main(int argc, char** argv) {
  CLI::App app{
      "can-decode: decode candump output of the surface-finishing cell's CAN bus.\n"
      "Reads plain `candump IFACE` lines, `candump -L` or `candump -l` log files (from FILE or\n"
      "stdin) and prints one line per frame: NMT, SYNC, EMCY, PDOs in SI units (controlword\n"
      "command, CiA 402 state, torque N·m, position rad, velocity rad/s), SDO (object, value,\n"
      "abort name), heartbeats, and the ATI F/T sensor's frames (the wrench in N and N·m once\n"
      "the log holds the bring-up's MATRIX_ROW and COUNTS_PER_UNIT replies). Lines that are no\n"
      "frame are reported on stderr with their line number and skipped.\n"
      "Examples:\n"
      "  candump vcan0 | can-decode\n"
      "  can-decode out/run1/bus.log --bus-load --period-s 0.004\n"
      "  can-decode --dbc > tools/cell.dbc\n"
      "  can-decode --dbc --no-ati --cia401-node 3 --nodes 1,2 --rated-torque-nm 2.0,3.9 --counts-per-rev 102400 "
      "> tools/fivebar.dbc\n"
      "  can-decode --dbc --nodes 1,2 --rated-torque-nm 1.3,1.3 --counts-per-rev 131072 --load-counts-per-rev "
      "1048576 > tools/elastic.dbc\n"
      "  can-decode --dbc --fd --nodes 1,2 --rated-torque-nm 1.3,1.3 --counts-per-rev 131072 --load-counts-per-rev "
      "1048576 > tools/elastic_fd.dbc"};
  std::string input = "-";
  std::string base_text = "0x01";
  std::string nodes_text = "1,2";
  std::string torques_text = "245,40";
  std::uint32_t counts_per_rev = hil::tools::CellBus{}.counts_per_rev;
  bool bus_load = false;
  double period_s = 0.004;
  double bitrate = 1e6;
  bool dbc = false;
  bool quiet = false;
  app.add_option("FILE", input, "candump text to decode: a file, or - for stdin")->capture_default_str();
  app.add_option("--base", base_text,
                 "7-bit ATI base of the F/T sensor; its 16 IDs are (base<<4)|0x0..0xF (0x01: 0x010..0x01F)")
      ->capture_default_str();
  app.add_option("--nodes", nodes_text, "CANopen node IDs of the CiA 402 drives, comma separated")
      ->capture_default_str();
  app.add_option("--rated-torque-nm", torques_text,
                 "rated torque 0x6076 of each drive in N·m, in --nodes order (one value: all drives); "
                 "1 permille of 0x6071/0x6077 = rated/1000 N·m")
      ->capture_default_str();
  app.add_option("--counts-per-rev", counts_per_rev,
                 "encoder increments per revolution (0x608F:01); position rad = counts·2π/this")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  std::uint32_t load_counts_per_rev = 0;
  app.add_option("--load-counts-per-rev", load_counts_per_rev,
                 "increments per revolution of the drives' load-side encoders (TPDO3 {0x60E4:01, 0x60E5:01}, "
                 "the elastic cell: 1048576); 0: TPDO3 decoded in counts only and left out of --dbc")
      ->capture_default_str();
  std::string cia401_text;
  app.add_option("--cia401-node", cia401_text,
                 "node ID of a CiA 401 analogue input module (force sensor front end): names its TPDO1 "
                 "{0x6401:01..03}, EMCY, SDO and heartbeat; none by default");
  app.add_flag("--bus-load", bus_load,
               "after decoding, print the bits per control cycle (worst-case stuffing, SFF "
               "8n+47+floor((34+8n-1)/4) incl. 3-bit IFS; CAN FD frames in nominal bit times, see "
               "--data-bitrate; a cycle starts at each SYNC), mean and worst, the "
               "highest cycle rate keeping the bus under 70 %, and the utilisation at --period-s");
  app.add_option("--period-s", period_s, "control period in s for the --bus-load utilisation")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_option("--bitrate", bitrate, "nominal CAN bit rate in bit/s for --bus-load")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  double data_bitrate = hil::runner::FdBitRates{}.data_bps;
  app.add_option("--data-bitrate", data_bitrate,
                 "CAN FD data-phase bit rate in bit/s for --bus-load: an FD frame with BRS counts its arbitration "
                 "at --bitrate and its data phase at this rate, in nominal bit times (hil/lib/bus_load.hpp)")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_flag("--dbc", dbc,
               "print the cell's DBC file (generated from the code's constants and --nodes/--rated-torque-nm/"
               "--counts-per-rev/--load-counts-per-rev/--base) and exit; tools/cell.dbc is the default output");
  bool can_fd = false;
  app.add_flag("--fd", can_fd,
               "with --dbc: the drives' PDOs as CAN FD frames with BRS (devices.can_fd); with --load-counts-per-rev "
               "both encoders in one 16-byte TPDO1 and no TPDO3 (tools/elastic_fd.dbc)");
  bool no_ati = false;
  app.add_flag("--no-ati", no_ati,
               "with --dbc: leave out the ATI F/T sensor's messages (a cell without it, e.g. the five-bar: "
               "`--dbc --no-ati --cia401-node 3 --rated-torque-nm 2.0,3.9 --counts-per-rev 102400`)");
  app.add_flag("-q,--quiet", quiet, "with --bus-load: print only the bus-load summary, not every frame");
  CLI11_PARSE(app, argc, argv);

  try {
    const auto base = static_cast<std::uint8_t>(hil::tools::parse_unsigned(base_text, 0x7F, "--base"));
    hil::tools::CellBus bus = hil::tools::make_cell_bus(nodes_text, torques_text, counts_per_rev, base);
    bus.load_counts_per_rev = load_counts_per_rev;
    bus.can_fd = can_fd;
    if (!cia401_text.empty()) {
      bus.cia401_node = static_cast<std::uint8_t>(hil::tools::parse_unsigned(cia401_text, 127, "--cia401-node"));
      bus.validate();
    }
    if (dbc) {
      const auto ati = no_ati ? std::string_view{} : hil::tools::embedded_ati_dbc();
      if (ati.empty() && !no_ati)
        std::cerr << "can-decode: warning: drivers/ati/ft_sensor.dbc was missing at build time; the DBC has no "
                     "sensor messages\n";
      std::cout << hil::tools::generate_cell_dbc(bus, ati);
      return 0;
    }
    hil::tools::FrameDecoder decoder(bus);
    std::ifstream file;
    std::istream* in = &std::cin;
    if (input != "-") {
      file.open(input);
      if (!file) {
        std::cerr << "can-decode: cannot open '" << input << "' for reading (give a candump file or - for stdin)\n";
        return 2;
      }
      in = &file;
    }
    std::ofstream null_out;
    std::ostream& out = (quiet && bus_load) ? static_cast<std::ostream&>(null_out) : std::cout;
    if (quiet && bus_load) null_out.setstate(std::ios::badbit);
    const auto summary = hil::tools::decode_log(*in, out, std::cerr, decoder, bus_load);
    if (summary.malformed > 0)
      std::cerr << "can-decode: " << summary.malformed << " of " << summary.lines
                << " lines were not frames and were skipped\n";
    if (bus_load) {
      const auto report = hil::tools::make_bus_load_report(summary.recorded, decoder, period_s,
                                                           hil::runner::FdBitRates{bitrate, data_bitrate});
      std::cout << hil::tools::format_bus_load_report(report);
    }
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "can-decode: " << e.what() << '\n';
    return 2;
  }
}
