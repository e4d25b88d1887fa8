// Writes the seed inputs that are not files of the repository (scripts/fuzz.sh runs it):
//   fuzz_seeds DIR
// creates DIR/<target>/ for the targets whose inputs are binary or carry a type choice in their
// first bytes: recordings made with the project's own McapWriter (whole, with many chunks, cut
// short), CDR payloads and YAML/JSON texts of every repository type, and rig protocol streams
// made with the protocol's encoder, and the repository's candump logs as the CAN and CANopen
// targets read frames (frame streams, SDO client operations, cannelloni datagrams). The text
// formats' seeds (graphs, test files, IDL, candump logs) are the repository's files, which the
// script copies.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "can/candump_bus.h"
#include "can/cannelloni_bus.h"
#include "frame_stream.h"
#include "fuzz_support.h"
#include "hand/sensor_hub/hub_protocol.h"
#include "hand/valve_terminal/terminal_model.h"
#include "hand/valve_terminal/valve_protocol.h"
#include "monitor/mcap.h"
#include "neck/imu_link/imu_protocol.h"
#include "plexus/canopen/cob_id.h"
#include "plexus/canopen/sdo.h"
#include "pneunet/rig_driver/rig_protocol.h"
#include "reflect/idl_parser.h"
#include "reflect/idl_writer.h"
#include "reflect/value_text.h"

namespace {

namespace fs = std::filesystem;
using plexus::fuzz::Broken;
using Bytes = std::vector<std::uint8_t>;

void WriteSeed(const fs::path& path, const Bytes& bytes) {
  fs::create_directories(path.parent_path());
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(bytes.data()),
            static_cast<std::streamsize>(bytes.size()));
  if (!out) Broken("cannot write " + path.string());
}

Bytes Concat(std::initializer_list<Bytes> parts) {
  Bytes all;
  for (const Bytes& part : parts) all.insert(all.end(), part.begin(), part.end());
  return all;
}

Bytes Text(std::string_view text) { return Bytes(text.begin(), text.end()); }

Bytes ReadBytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return Bytes(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

template <typename T>
T Check(plexus::Result<T> result) {
  if (!result.ok()) Broken(result.message());
  return std::move(result).value();
}

// Recordings of the repository's types as `plexus record` writes them: schemas as WriteIdl's
// text, payloads as DDS serialized samples.
void WriteMcapSeeds(const fs::path& dir) {
  const auto& repository = plexus::fuzz::Repository();
  struct Recording {
    const char* name;
    std::uint64_t chunk_size;
    int messages;
  };
  for (const Recording& recording :
       {Recording{"empty", 1 << 20, 0}, Recording{"one_chunk", 1 << 20, 6},
        Recording{"many_chunks", 96, 12}}) {
    const fs::path path = dir / (std::string(recording.name) + ".mcap");
    fs::create_directories(dir);
    auto writer = Check(plexus::monitor::McapWriter::Create(
        path, {.profile = "ros2", .chunk_size = recording.chunk_size}));
    std::vector<std::pair<std::uint16_t, const plexus::reflect::Type*>> channels;
    for (std::size_t i = 0; i < 3 && recording.messages > 0; ++i) {
      const plexus::reflect::Type* type = repository.structs[i * 5 % repository.structs.size()];
      const std::string idl = plexus::reflect::WriteIdl(*type);
      const std::uint16_t schema = writer.AddSchema(type->name, "omgidl", Text(idl));
      channels.push_back({writer.AddChannel(schema, "/topic" + std::to_string(i), "cdr",
                                            {{"offered_qos_profiles", "reliable"}}),
                          type});
    }
    if (recording.messages > 0)
      channels.push_back({writer.AddChannel(0, "/log", "json", {}), nullptr});
    for (int i = 0; i < recording.messages; ++i) {
      const auto& [channel, type] = channels[i % channels.size()];
      const Bytes payload = type == nullptr
                                ? Text("{\"i\": " + std::to_string(i) + "}")
                                : Check(EncodeSample(*type, plexus::reflect::DefaultValue(*type)));
      const plexus::Status written =
          writer.WriteMessage(channel, static_cast<std::uint32_t>(i), 1000 + i, 900 + i, payload);
      if (!written.ok()) Broken(written.message());
    }
    Check(writer.Close());
  }
  // Cut short, as a recorder killed mid-file leaves it: in a chunk, and in the summary.
  const Bytes whole = ReadBytes(dir / "many_chunks.mcap");
  WriteSeed(dir / "cut_in_chunk.mcap", Bytes(whole.begin(), whole.begin() + whole.size() / 3));
  WriteSeed(dir / "cut_in_summary.mcap", Bytes(whole.begin(), whole.end() - 40));
}

// For each repository type: its default sample in the three layouts the target decodes, and an
// IDL file of the repository with a payload for its first struct.
void WriteCdrSeeds(const fs::path& dir) {
  const auto& structs = plexus::fuzz::Repository().structs;
  for (std::size_t i = 0; i < structs.size(); ++i) {
    const plexus::reflect::Type& type = *structs[i];
    const plexus::reflect::Value sample = plexus::reflect::DefaultValue(type);
    const auto choice = static_cast<std::uint8_t>(i);
    const std::string name = std::to_string(i) + "_" + type.name.substr(type.name.rfind(':') + 1);
    using plexus::reflect::Endianness;
    WriteSeed(dir / (name + "_sample"),
              Concat({{2, choice}, Check(EncodeSample(type, sample, Endianness::kLittle))}));
    WriteSeed(dir / (name + "_cdr_le"),
              Concat({{0, choice}, Check(EncodeCdr(type, sample, Endianness::kLittle))}));
    WriteSeed(dir / (name + "_cdr_be"),
              Concat({{4, choice}, Check(EncodeCdr(type, sample, Endianness::kBig))}));
  }
  for (const auto& source : plexus::fuzz::RepositoryIdlSources()) {
    const auto parsed =
        plexus::reflect::ParseIdl({source, plexus::fuzz::RepositoryIdl("common.idl")});
    const auto own = plexus::fuzz::StructTypes(parsed.registry);
    if (own.empty()) continue;
    const Bytes payload = Check(EncodeSample(*own[0], plexus::reflect::DefaultValue(*own[0])));
    WriteSeed(dir / ("idl_" + source.file), Concat({{3, 0}, Text(source.text), {0}, payload}));
  }
}

void WriteValueTextSeeds(const fs::path& dir) {
  const auto& structs = plexus::fuzz::Repository().structs;
  for (std::size_t i = 0; i < structs.size(); ++i) {
    const plexus::reflect::Type& type = *structs[i];
    const plexus::reflect::Value sample = plexus::reflect::DefaultValue(type);
    const Bytes choice = {static_cast<std::uint8_t>(i)};
    const std::string name = std::to_string(i) + "_" + type.name.substr(type.name.rfind(':') + 1);
    WriteSeed(dir / (name + ".yaml"), Concat({choice, Text(FormatYaml(type, sample))}));
    WriteSeed(dir / (name + "_flow.yaml"),
              Concat({choice, Text(FormatYaml(type, sample, {.flow_lists = true}))}));
    WriteSeed(dir / (name + ".json"), Concat({choice, Text(FormatJson(type, sample))}));
  }
}

// Streams as each end receives them: clean, and damaged in the ways PROTOCOL.md describes.
void WriteRigSeeds(const fs::path& dir) {
  namespace rig = plexus::pneunet::rig;
  const std::string hello = rig::Encode(rig::Hello{.firmware = 1, .reset_cause = 2});
  std::string readings;
  for (std::uint32_t seq = 0; seq < 4; ++seq) {
    readings += rig::Encode(rig::Reading{
        .seq = seq, .board_ms = 20 * seq, .adc = 500 + seq, .duty_permille = 250 * seq});
  }
  const std::string commands = rig::Encode(rig::DutyCommand{.seq = 3, .duty_permille = 500}) +
                               rig::Encode(rig::DutyCommand{.seq = 4, .duty_permille = 1000});
  const std::uint8_t host = 0x0e;   // receiver host, 8 bytes per Feed()
  const std::uint8_t board = 0x07;  // receiver board, 4 bytes per Feed()
  const auto seed = [&](const char* name, std::uint8_t first, const std::string& stream) {
    WriteSeed(dir / name, Concat({{first}, Text(stream)}));
  };
  seed("host_clean", host, hello + readings);
  seed("host_whole_feed", 0xfe, hello + readings);
  seed("host_crlf", host, "$S,7,1234,512,250*61\r\n$H,1,2*4B\r\n");
  seed("host_damaged", host,
       "noise$S,2,90,500,0*66\n$S,4,40,$S,6,1,2*4A\n$X,1*59\n$S,1,2,3,4\n" + readings);
  seed("host_long_line", host, "$S," + std::string(80, '9') + "*00\n" + hello);
  seed("board_clean", board, commands);
  seed("board_damaged", board, "$D,3,500*42\n$D,3,1001*00\n\r\r$D,x" + commands);
}

// The valve terminal's: one datagram of each type, to the receiver that takes it.
void WriteValveSeeds(const fs::path& dir) {
  namespace valve = plexus::hand::valve;
  valve::Setpoint setpoint{.mode = valve::Mode::kPressure};
  setpoint.pressure_pa.fill(201325.0F);
  valve::State state{.seq_echo = 4,
                     .config_seq = 1,
                     .terminal_time_us = 123456,
                     .status = valve::kStatusSlewLimited,
                     .mode = valve::Mode::kPressure,
                     .supply_pa = 501325.0F,
                     .exhaust_pa = 101325.0F};
  state.measured_pa.fill(190000.0F);
  state.active_pa.fill(201325.0F);
  const auto seed = [&](const char* name, std::uint8_t first, const valve::Datagram& datagram) {
    WriteSeed(dir / name, Concat({{first}, Text(valve::Encode(datagram))}));
  };
  seed("setpoint", 1, {.seq = 4, .message = setpoint});
  seed("config", 1,
       {.seq = 1, .message = valve::TerminalModel::DefaultConfig(valve::kStandardAtmospherePa)});
  seed("state", 0, {.seq = 9, .message = state});
}

// The sensor hub's: a stream each way, with gaps, and one datagram each way.
void WriteHubSeeds(const fs::path& dir) {
  namespace hub = plexus::hand::hub;
  hub::ImuFrame imu{.sample_counter = 7, .count = 11};
  for (std::uint8_t id = 0; id < 11; ++id) {
    imu.entries[id] = {.sensor_id = id,
                       .status = hub::kStatusPresent | hub::kStatusFusion,
                       .calib_stat = 0xFF,
                       .acc = {0, 0, 981},
                       .gyr = {1, -1, static_cast<std::int16_t>(id)},
                       .mag = {320, 0, -640},
                       .quat = {16384, 0, 0, 0},
                       .dt_us = static_cast<std::int16_t>(-800 * id)};
  }
  hub::HubStatus status{.firmware = 1, .cycle_us = 9000, .bus_count = 2, .sensor_count = 2};
  status.sensors[1] = {.sensor_id = 5, .chip_id = 0xA0, .bus = 1};
  std::string to_host;
  for (std::uint16_t seq = 0; seq < 3; ++seq) {
    imu.sample_counter = seq;
    to_host +=
        hub::EncodeSerial(hub::Frame{.seq = seq, .hub_time_us = 10000u * seq, .message = imu});
  }
  to_host += hub::EncodeSerial(hub::Frame{.seq = 3, .message = status});
  to_host += hub::EncodeSerial(hub::Frame{.seq = 4, .message = hub::Ack{.echo = 5}});
  to_host += hub::EncodeSerial(hub::Frame{.seq = 5, .message = hub::CalibBlob{.sensor_id = 2}});
  std::string to_hub;
  for (const hub::Message& command :
       {hub::Message{hub::SetMode{}}, hub::Message{hub::GetCalib{.sensor_id = 1}},
        hub::Message{hub::SetCalib{.sensor_id = 1}}, hub::Message{hub::Reset{}},
        hub::Message{hub::Sync{.host_time_ns = 1}}}) {
    to_hub += hub::EncodeSerial(hub::Frame{.message = command});
  }
  const auto seed = [&](const char* name, std::uint8_t first, const std::string& bytes) {
    WriteSeed(dir / name, Concat({{first}, Text(bytes)}));
  };
  seed("host_stream", 0x1c, to_host);                    // from the hub, 8 bytes per Feed()
  seed("host_gaps", 0x9c, to_host.substr(5) + to_host);  // a gap after each Feed()
  seed("hub_stream", 0x0d, to_hub);                      // from the host, 4 bytes per Feed()
  seed("host_datagram", 0x02, hub::EncodeRaw(hub::Frame{.message = imu}));
  seed("hub_datagram", 0x03, hub::EncodeRaw(hub::Frame{.message = hub::SetMode{}}));
}

// The neck IMU's streams as each end receives them: legacy, binary, the switch, damage.
void WriteImuSeeds(const fs::path& dir) {
  namespace imu = plexus::neck::imu;
  const std::string info = imu::Encode(imu::Frame{.message = imu::Info{.firmware = 1,
                                                                       .mpu_who_am_i = 0x71,
                                                                       .mag_who_am_i = 0x48,
                                                                       .mag_asa = {176, 177, 165},
                                                                       .output_rate_hz = 200,
                                                                       .mag_rate_hz = 100,
                                                                       .stream_rate_hz = 200,
                                                                       .reset_cause = 2}});
  std::string samples;
  for (std::uint16_t seq = 1; seq < 5; ++seq) {
    samples += imu::Encode(
        imu::Frame{.seq = seq,
                   .device_us = 5000u * seq,
                   .message = imu::Sample{.accel = {static_cast<std::int16_t>(seq), -2, 16384},
                                          .mag = {0, 167, 247},
                                          .status = static_cast<std::uint8_t>(seq % 2)}});
  }
  const std::string legacy = "123\ni12.34,o123.45\ni-0.50,o359.99\n";
  const std::string to_board = "ii" + imu::EncodeSwitchToBinary(200, 0) +
                               imu::Encode(imu::Frame{.seq = 1, .message = imu::Legacy{}});
  const auto seed = [&](const char* name, std::uint8_t first, const std::string& stream) {
    WriteSeed(dir / name, Concat({{first}, Text(stream)}));
  };
  seed("host_legacy", 0x1c, legacy);  // host, 8 bytes per Feed()
  seed("host_binary", 0x1c, std::string(1, '\0') + info + samples);
  seed("host_switch", 0xfc, legacy + std::string(1, '\0') + info + samples);
  seed("host_gaps", 0x1e, samples.substr(0, 20) + "123\n" + samples);  // gaps after each Feed()
  seed("host_damaged", 0x1c, "noise\n" + samples.substr(3) + "inan,o1\n" + samples);
  seed("board_requests", 0x0d, to_board);  // board, 4 bytes per Feed()
}

// The conversations of the CANopen plugin's golden files, each as every CAN target reads it.
void WriteCanSeeds(const fs::path& dir) {
  namespace can = plexus::can;
  namespace cmd = plexus::canopen::sdo_command;
  const fs::path source = PLEXUS_SOURCE_DIR;
  std::vector<fs::path> logs;
  for (const fs::path& folder :
       {source / "plugins/canopen/testdata", source / "plugins/canopen/ipos_sim/testdata"}) {
    for (const auto& entry : fs::directory_iterator(folder)) {
      if (entry.path().extension() == ".log") logs.push_back(entry.path());
    }
  }
  std::sort(logs.begin(), logs.end());
  const std::uint32_t request = plexus::canopen::CobId(plexus::canopen::Service::kSdoRequest, 1);
  const std::uint32_t response = plexus::canopen::CobId(plexus::canopen::Service::kSdoResponse, 1);
  for (const fs::path& log : logs) {
    const std::vector<can::CandumpLine> lines = Check(can::ReadCandumpFile(log.string()));
    const std::string name =
        log.parent_path().parent_path().filename().string() + "_" + log.stem().string();
    Bytes all{0};      // canopen_describe: byte 0 chooses no PDO map
    Bytes timed;       // sdo_server: 1 ms steps
    Bytes to_drive;    // ipos_sim: what the master said, 1 ms steps
    Bytes operations;  // sdo_client
    plexus::TimeNs last = lines.empty() ? 0 : lines.front().timestamp_ns;
    plexus::TimeNs last_to_drive = last;
    for (const can::CandumpLine& line : lines) {
      const can::Frame& frame = line.frame;
      plexus::fuzz::AppendStreamFrame(frame, 0, all);
      plexus::fuzz::AppendStreamFrame(frame, (line.timestamp_ns - last) / 1'000'000, timed);
      if (line.direction != can::Direction::kReceived) {
        plexus::fuzz::AppendStreamFrame(frame, (line.timestamp_ns - last_to_drive) / 1'000'000,
                                        to_drive);
        last_to_drive = line.timestamp_ns;
      }
      if (const plexus::TimeNs ms = (line.timestamp_ns - last) / 1'000'000; ms > 0) {
        operations.insert(operations.end(),
                          {3, static_cast<std::uint8_t>(std::min<plexus::TimeNs>(ms, 255))});
      }
      last = line.timestamp_ns;
      if (frame.extended || frame.remote || frame.dlc != 8) continue;
      const std::uint8_t byte0 = frame.data[0];
      if (frame.id == response) {
        operations.push_back(2 | 8 << 4);
        operations.insert(operations.end(), frame.data.begin(), frame.data.end());
      } else if (frame.id == request && cmd::Specifier(byte0) == cmd::kInitiateUpload) {
        operations.insert(operations.end(), {0, frame.data[1], frame.data[2], frame.data[3]});
      } else if (frame.id == request && cmd::Specifier(byte0) == cmd::kInitiateDownload) {
        const std::size_t size =
            byte0 & cmd::kExpeditedBit
                ? (byte0 & cmd::kSizeBit ? 4 - (byte0 >> 2 & 3) : 4)
                : std::min<std::size_t>(plexus::canopen::SdoPayload(frame), 255);
        operations.insert(operations.end(), {1, frame.data[1], frame.data[2], frame.data[3],
                                             static_cast<std::uint8_t>(size)});
        for (std::size_t i = 0; i < size; ++i) {
          operations.push_back(i < 4 ? frame.data[4 + i] : static_cast<std::uint8_t>('a' + i % 26));
        }
      }
    }
    WriteSeed(dir / "canopen_describe" / name, all);
    WriteSeed(dir / "sdo_server" / name, timed);
    WriteSeed(dir / "ipos_sim" / name, to_drive);
    WriteSeed(dir / "sdo_client" / name, operations);

    // cannelloni: the log's first frames in one datagram, and each of its first frames alone.
    std::vector<std::uint8_t> buffer(1472);
    can::cannelloni::DatagramWriter writer(buffer);
    for (std::size_t i = 0; i < lines.size() && writer.Append(lines[i].frame); ++i) {
    }
    const auto datagram = writer.Finish(static_cast<std::uint8_t>(lines.size()));
    WriteSeed(dir / "cannelloni" / name, Bytes(datagram.begin(), datagram.end()));
  }
  // TPDO1 of node 1 mapped as the drive maps it: statusword, position actual.
  Bytes mapped = {2, 2, 0x41, 0x60, 0, 16, 0x64, 0x60, 0, 32, 0x81, 0x01};
  can::Frame tpdo = can::Frame::Standard(0x181, {0x37, 0x06, 0x00, 0x10, 0x00, 0x00});
  plexus::fuzz::AppendStreamFrame(tpdo, 0, mapped);
  WriteSeed(dir / "canopen_describe" / "mapped_tpdo1", mapped);

  // Frames of each kind the tunnel carries: extended, remote, error, and a CAN FD one.
  std::vector<std::uint8_t> buffer(1472);
  can::cannelloni::DatagramWriter writer(buffer);
  can::Frame extended = can::Frame::Standard(0x1234, {1, 2, 3});
  extended.extended = true;
  extended.id = 0x1F334455;
  can::Frame remote = can::Frame::Standard(0x701, {});
  remote.remote = true;
  remote.dlc = 1;
  can::Frame error = can::Frame::Standard(can::error_class::kController, {0, 0x10});
  error.error = true;
  for (const can::Frame& frame : {extended, remote, error}) writer.Append(frame);
  const auto kinds = writer.Finish(200);
  WriteSeed(dir / "cannelloni" / "kinds", Bytes(kinds.begin(), kinds.end()));
  WriteSeed(dir / "cannelloni" / "fd_frame",
            {2, 0, 9, 0, 1, 0, 0, 1, 0x23, 0x80 | 12, 0x04, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12});
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s DIR\n", argv[0]);
    return 2;
  }
  const fs::path dir = argv[1];
  WriteMcapSeeds(dir / "mcap_reader");
  WriteCdrSeeds(dir / "cdr_decoder");
  WriteValueTextSeeds(dir / "value_text");
  WriteRigSeeds(dir / "rig_protocol");
  WriteImuSeeds(dir / "imu_protocol");
  WriteValveSeeds(dir / "valve_protocol");
  WriteHubSeeds(dir / "hub_protocol");
  WriteCanSeeds(dir);
  return 0;
}
