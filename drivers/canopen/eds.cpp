#include "drivers/canopen/eds.hpp"

#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "drivers/canopen/communication_objects.hpp"

namespace hil::canopen {

namespace {

std::string hex(std::uint64_t v, int width) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "0x%0*llX", width, static_cast<unsigned long long>(v));
  return buf;
}

std::string section_name(std::uint16_t index) {
  char buf[8];
  std::snprintf(buf, sizeof buf, "%04X", unsigned{index});
  return buf;
}

std::string sub_section_name(std::uint16_t index, std::uint8_t sub) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "%04Xsub%X", unsigned{index}, unsigned{sub});
  return buf;
}

/// EDS text of wire bytes: unsigned as hex, signed/real decimal, strings raw.
std::string value_text(std::span<const std::uint8_t> b, DataType type) {
  switch (type) {
    case DataType::kVisibleString: return std::string(b.begin(), b.end());
    case DataType::kBoolean: return (!b.empty() && b[0]) ? "1" : "0";
    case DataType::kUnsigned8:
    case DataType::kUnsigned16:
    case DataType::kUnsigned32:
      return hex(static_cast<std::uint64_t>(ObjectDictionary::decode_numeric(b, type)),
                 static_cast<int>(2 * size_bytes(type)));
    case DataType::kInteger8:
    case DataType::kInteger16:
    case DataType::kInteger32:
      return std::to_string(static_cast<long long>(ObjectDictionary::decode_numeric(b, type)));
    case DataType::kReal32: {
      char buf[64];
      std::snprintf(buf, sizeof buf, "%.9g", ObjectDictionary::decode_numeric(b, type));
      return buf;
    }
  }
  return "";
}

std::string literal_value_text(const OdLiteral& v, DataType type, const std::string& what) {
  return value_text(ObjectDictionary::encode_literal(v, type, what), type);
}

void write_entry_keys(std::ostringstream& out, const std::string& name, const OdEntry& e,
                      const std::string& what) {
  out << "ParameterName=" << name << "\n";
  out << "ObjectType=0x7\n";
  out << "DataType=" << hex(static_cast<unsigned>(e.type), 4) << "\n";
  out << "AccessType=" << to_string(e.access) << "\n";
  out << "DefaultValue=" << literal_value_text(e.default_value, e.type, what) << "\n";
  out << "PDOMapping=" << (e.pdo_mappable ? 1 : 0) << "\n";
  if (e.low_limit) out << "LowLimit=" << literal_value_text(*e.low_limit, e.type, what) << "\n";
  if (e.high_limit) out << "HighLimit=" << literal_value_text(*e.high_limit, e.type, what) << "\n";
}

void write_object_list(std::ostringstream& out, const char* section,
                       const std::vector<std::uint16_t>& list) {
  out << "[" << section << "]\n";
  out << "SupportedObjects=" << list.size() << "\n";
  for (std::size_t i = 0; i < list.size(); ++i) out << (i + 1) << "=" << hex(list[i], 4) << "\n";
  out << "\n";
}

std::string trim(std::string_view s) {
  std::size_t a = 0, b = s.size();
  while (a < b && std::isspace(static_cast<unsigned char>(s[a]))) ++a;
  while (b > a && std::isspace(static_cast<unsigned char>(s[b - 1]))) --b;
  return std::string(s.substr(a, b - a));
}

std::string upper(std::string s) {
  for (char& c : s) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return s;
}

bool parse_number(const std::string& text, double& out) {
  if (text.empty()) return false;
  const char* begin = text.c_str();
  char* end = nullptr;
  if (text.find_first_of(".eE") != std::string::npos && text.rfind("0x", 0) != 0 &&
      text.rfind("0X", 0) != 0) {
    out = std::strtod(begin, &end);
  } else {
    out = static_cast<double>(std::strtoll(begin, &end, 0));
  }
  return end && *end == '\0';
}

}  // namespace

std::string generate_eds(const ObjectDictionary& od, const EdsFileInfo& info) {
  for (std::uint16_t index : {od::kDeviceType, od::kErrorRegister, od::kIdentity}) {
    if (!od.contains(index)) {
      throw OdError("generate_eds: mandatory object " + section_name(index) +
                    " is missing from the object dictionary");
    }
  }
  auto u32_or0 = [&](std::uint16_t index, std::uint8_t sub) -> std::uint32_t {
    const auto b = od.bytes(index, sub);
    return b.size() == 4 ? get_le<std::uint32_t>(b.data()) : 0;
  };
  std::string product = info.product_name;
  if (product.empty() && od.contains(od::kDeviceName, 0)) {
    const auto b = od.bytes(od::kDeviceName, 0);
    product.assign(b.begin(), b.end());
  }
  unsigned n_rx = 0, n_tx = 0;
  for (unsigned k = 0; k < od::kPdoCount; ++k) {
    if (od.contains(static_cast<std::uint16_t>(od::kRpdoCommunication + k))) ++n_rx;
    if (od.contains(static_cast<std::uint16_t>(od::kTpdoCommunication + k))) ++n_tx;
  }

  std::ostringstream out;
  out << "; CiA 306 Electronic Data Sheet generated from the object dictionary by "
         "hil::canopen::generate_eds. Do not edit: change the OD table and regenerate.\n\n";
  out << "[FileInfo]\n"
      << "FileName=" << info.file_name << "\n"
      << "FileVersion=" << info.file_version << "\n"
      << "FileRevision=" << info.file_revision << "\n"
      << "EDSVersion=4.0\n"
      << "Description=" << info.description << "\n"
      << "CreationTime=" << info.creation_time << "\n"
      << "CreationDate=" << info.creation_date << "\n"
      << "CreatedBy=" << info.created_by << "\n"
      << "ModificationTime=" << info.creation_time << "\n"
      << "ModificationDate=" << info.creation_date << "\n"
      << "ModifiedBy=" << info.created_by << "\n\n";
  out << "[DeviceInfo]\n"
      << "VendorName=" << info.vendor_name << "\n"
      << "VendorNumber=" << hex(u32_or0(od::kIdentity, 1), 8) << "\n"
      << "ProductName=" << product << "\n"
      << "ProductNumber=" << hex(u32_or0(od::kIdentity, 2), 8) << "\n"
      << "RevisionNumber=" << hex(u32_or0(od::kIdentity, 3), 8) << "\n"
      << "OrderCode=\n"
      << "BaudRate_10=0\nBaudRate_20=0\nBaudRate_50=0\nBaudRate_125=1\nBaudRate_250=1\n"
      << "BaudRate_500=1\nBaudRate_800=0\nBaudRate_1000=1\n"
      << "SimpleBootUpMaster=0\nSimpleBootUpSlave=1\nGranularity=8\n"
      << "DynamicChannelsSupported=0\nGroupMessaging=0\n"
      << "NrOfRXPDO=" << n_rx << "\nNrOfTXPDO=" << n_tx << "\nLSS_Supported=0\n\n";
  out << "[DummyUsage]\n";
  for (unsigned d = 1; d <= 7; ++d) out << "Dummy000" << d << "=" << (d == 1 ? 0 : 1) << "\n";
  out << "\n";

  std::vector<std::uint16_t> mandatory, optional, manufacturer;
  for (const auto& [index, obj] : od.objects()) {
    if (index == od::kDeviceType || index == od::kErrorRegister || index == od::kIdentity) {
      mandatory.push_back(index);
    } else if (index >= 0x2000 && index <= 0x5FFF) {
      manufacturer.push_back(index);
    } else {
      optional.push_back(index);
    }
  }
  write_object_list(out, "MandatoryObjects", mandatory);
  write_object_list(out, "OptionalObjects", optional);
  write_object_list(out, "ManufacturerObjects", manufacturer);

  for (const auto& [index, obj] : od.objects()) {
    out << "[" << section_name(index) << "]\n";
    if (obj.kind == ObjectKind::kVar) {
      write_entry_keys(out, obj.name, obj.entries.front(), format_address(index, 0));
      out << "\n";
      continue;
    }
    out << "ParameterName=" << obj.name << "\n"
        << "ObjectType=" << hex(static_cast<unsigned>(obj.kind), 1) << "\n"
        << "SubNumber=" << obj.entries.size() << "\n\n";
    for (const OdEntry& e : obj.entries) {
      out << "[" << sub_section_name(index, e.subindex) << "]\n";
      write_entry_keys(out, e.name, e, format_address(index, e.subindex));
      out << "\n";
    }
  }
  return out.str();
}

void write_eds_file(const std::string& path, const ObjectDictionary& od, const EdsFileInfo& info) {
  const std::string text = generate_eds(od, info);
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  if (!f) throw CanopenError("cannot open EDS file '" + path + "' for writing");
  f << text;
  f.close();
  if (!f) throw CanopenError("writing EDS file '" + path + "' failed");
}

IniFile parse_ini(std::string_view text) {
  IniFile ini;
  std::string current;
  std::size_t line_no = 0;
  std::size_t pos = 0;
  while (pos <= text.size()) {
    const std::size_t nl = text.find('\n', pos);
    const std::string_view raw =
        text.substr(pos, nl == std::string_view::npos ? std::string_view::npos : nl - pos);
    pos = nl == std::string_view::npos ? text.size() + 1 : nl + 1;
    ++line_no;
    const std::string line = trim(raw);
    if (line.empty() || line[0] == ';') continue;
    if (line.front() == '[') {
      if (line.back() != ']') {
        throw CanopenError("INI line " + std::to_string(line_no) + ": section header '" + line +
                           "' lacks the closing ']'");
      }
      current = upper(trim(line.substr(1, line.size() - 2)));
      ini[current];
      continue;
    }
    const std::size_t eq = line.find('=');
    if (eq == std::string::npos) {
      throw CanopenError("INI line " + std::to_string(line_no) + ": '" + line +
                         "' is neither a [section], a key=value pair nor a ; comment");
    }
    if (current.empty()) {
      throw CanopenError("INI line " + std::to_string(line_no) + ": key '" + line +
                         "' appears before the first [section]");
    }
    ini[current][trim(line.substr(0, eq))] = trim(line.substr(eq + 1));
  }
  return ini;
}

std::vector<std::string> compare_eds(const ObjectDictionary& od, std::string_view eds_text) {
  const IniFile ini = parse_ini(eds_text);
  std::vector<std::string> diffs;
  auto key = [](const std::map<std::string, std::string>& sec, const char* k) -> const std::string* {
    auto it = sec.find(k);
    return it == sec.end() ? nullptr : &it->second;
  };
  auto check_entry = [&](const std::string& sec_name, const std::string& name, const OdEntry& e,
                         std::uint16_t index) {
    const std::string where = "[" + sec_name + "] (" + format_address(index, e.subindex) + ")";
    auto it = ini.find(upper(sec_name));
    if (it == ini.end()) {
      diffs.push_back(where + ": section missing from the EDS");
      return;
    }
    const auto& sec = it->second;
    const std::string* pn = key(sec, "ParameterName");
    if (!pn || *pn != name) diffs.push_back(where + ": ParameterName '" + (pn ? *pn : "") + "', OD '" + name + "'");
    double v = 0;
    const std::string* dt = key(sec, "DataType");
    if (!dt || !parse_number(*dt, v) || static_cast<unsigned>(v) != static_cast<unsigned>(e.type)) {
      diffs.push_back(where + ": DataType '" + (dt ? *dt : "") + "', OD " + hex(static_cast<unsigned>(e.type), 4));
    }
    const std::string* at = key(sec, "AccessType");
    if (!at || upper(*at) != upper(to_string(e.access))) {
      diffs.push_back(where + ": AccessType '" + (at ? *at : "") + "', OD '" + to_string(e.access) + "'");
    }
    const std::string* pm = key(sec, "PDOMapping");
    if (!pm || !parse_number(*pm, v) || (v != 0) != e.pdo_mappable) {
      diffs.push_back(where + ": PDOMapping '" + (pm ? *pm : "") + "', OD " + (e.pdo_mappable ? "1" : "0"));
    }
    const std::string* dv = key(sec, "DefaultValue");
    const std::vector<std::uint8_t> def = ObjectDictionary::encode_literal(e.default_value, e.type, where);
    if (e.type == DataType::kVisibleString) {
      if (!dv || *dv != std::string(def.begin(), def.end())) {
        diffs.push_back(where + ": DefaultValue '" + (dv ? *dv : "") + "', OD '" +
                        std::string(def.begin(), def.end()) + "'");
      }
    } else {
      const double want = ObjectDictionary::decode_numeric(def, e.type);
      if (!dv || !parse_number(*dv, v) || std::fabs(v - want) > 1e-6 * std::max(1.0, std::fabs(want))) {
        diffs.push_back(where + ": DefaultValue '" + (dv ? *dv : "") + "', OD " + value_text(def, e.type));
      }
    }
  };
  for (const auto& [index, obj] : od.objects()) {
    if (obj.kind == ObjectKind::kVar) {
      check_entry(section_name(index), obj.name, obj.entries.front(), index);
      continue;
    }
    auto it = ini.find(section_name(index));
    if (it == ini.end()) {
      diffs.push_back("[" + section_name(index) + "]: section missing from the EDS");
      continue;
    }
    double v = 0;
    const std::string* sn = key(it->second, "SubNumber");
    if (!sn || !parse_number(*sn, v) || static_cast<std::size_t>(v) != obj.entries.size()) {
      diffs.push_back("[" + section_name(index) + "]: SubNumber '" + (sn ? *sn : "") + "', OD " +
                      std::to_string(obj.entries.size()));
    }
    const std::string* pn = key(it->second, "ParameterName");
    if (!pn || *pn != obj.name) {
      diffs.push_back("[" + section_name(index) + "]: ParameterName '" + (pn ? *pn : "") + "', OD '" + obj.name + "'");
    }
    for (const OdEntry& e : obj.entries) check_entry(sub_section_name(index, e.subindex), e.name, e, index);
  }
  // Every object section of the EDS must exist in the OD.
  for (const auto& [name, sec] : ini) {
    if (name.size() != 4 || name.find_first_not_of("0123456789ABCDEF") != std::string::npos) {
      if (name.size() > 7 && name.substr(4, 3) == "SUB" &&
          name.substr(0, 4).find_first_not_of("0123456789ABCDEF") == std::string::npos) {
        const auto index = static_cast<std::uint16_t>(std::strtoul(name.substr(0, 4).c_str(), nullptr, 16));
        const auto sub = static_cast<std::uint8_t>(std::strtoul(name.substr(7).c_str(), nullptr, 16));
        if (!od.contains(index, sub)) diffs.push_back("[" + name + "]: in the EDS but not in the OD");
      }
      continue;
    }
    const auto index = static_cast<std::uint16_t>(std::strtoul(name.c_str(), nullptr, 16));
    if (!od.contains(index)) diffs.push_back("[" + name + "]: in the EDS but not in the OD");
  }
  return diffs;
}

}  // namespace hil::canopen
