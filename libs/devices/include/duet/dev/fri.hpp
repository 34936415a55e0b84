// SPDX-License-Identifier: Apache-2.0
#pragma once
// KUKA Fast Research Interface 1.0 (LWR 4 + KRC 2lr), the datagrams of both sides, written from the documented
// layout (friComm.h of FRI 1.0: UDP, little-endian, 4-byte packing, 32-bit floats; no vendor header is used).
//   KRC → remote  measurement  916 bytes, datagramId 0x2006, every sample time (1–100 ms)
//   remote → KRC  command      376 bytes, datagramId 0x1005, one answer per measurement, reflSeqCount = the
//                                         measurement's sendSeqCount
// decode() checks size, id, the packetSize field, enums and that every float is finite before anything is used.
#include <cstddef>
#include <cstdint>

namespace duet::dev::fri {

inline constexpr std::size_t kMsrSize = 916, kCmdSize = 376;
inline constexpr std::uint16_t kMsrId = 0x2006, kCmdId = 0x1005;
inline constexpr int kJoints = 7, kUserSize = 16, kFrameDim = 12, kCartVec = 6;
inline constexpr std::uint16_t kDefaultPort = 49938;

enum class State : std::uint16_t { kOff = 0, kMon = 1, kCmd = 2 };
enum class Quality : std::uint16_t { kUnacceptable = 0, kBad = 1, kOk = 2, kPerfect = 3 };
/// robot.control: the KRC's control strategy.
enum class Control : std::uint16_t { kOther = 0, kPosition = 1, kCartImpedance = 2, kJointImpedance = 3 };
/// cmd.cmdFlags: which command fields are meant.
enum CmdFlag : std::uint32_t {
  kCmdJntPos = 0x0001, kCmdCartPos = 0x0010, kCmdJntTrq = 0x0100, kCmdTcpFT = 0x0200,
  kCmdJntStiff = 0x1000, kCmdJntDamp = 0x2000, kCmdCartStiff = 0x4000, kCmdCartDamp = 0x8000,
};
/// The KRL handshake of Duet's FRI program (README "KUKA LWR 4 over FRI"): the remote sets bit 0 of krl.boolData
/// ($FRI_FRM_BOOL[1]) to ask for command mode and clears it to leave; the KRL program answers with FRISTART/FRISTOP.
inline constexpr std::uint16_t kKrlRequestCommandMode = 0x0001;

struct Header {
  std::uint16_t send_seq{0}, refl_seq{0}, packet_size{0}, datagram_id{0};
};
struct KrlData {
  std::int32_t int_data[kUserSize]{};
  float real_data[kUserSize]{};
  std::uint16_t bool_data{0}, fill{0};
};
struct IntfStatistics {
  float answer_rate{0}, latency{0}, jitter{0}, miss_rate{0};
  std::uint32_t miss_counter{0};
};
struct IntfState {
  float timestamp{0};
  std::uint16_t state{0}, quality{0};
  float desired_msr_sample_time{0}, desired_cmd_sample_time{0}, safety_limits{0};
  IntfStatistics stat;
};
struct RobotState {
  std::uint16_t power{0}, control{0}, error{0}, warning{0};
  float temperature[kJoints]{};
};
struct RobotData {
  float msr_jnt_pos[kJoints]{}, msr_cart_pos[kFrameDim]{}, cmd_jnt_pos[kJoints]{}, cmd_jnt_pos_fri_offset[kJoints]{},
      cmd_cart_pos[kFrameDim]{}, cmd_cart_pos_fri_offset[kFrameDim]{}, msr_jnt_trq[kJoints]{}, est_ext_jnt_trq[kJoints]{},
      est_ext_tcp_ft[kCartVec]{}, jacobian[kJoints * kCartVec]{}, mass_matrix[kJoints * kJoints]{}, gravity[kJoints]{};
};
struct MsrData {
  Header head;
  KrlData krl;
  IntfState intf;
  RobotState robot;
  RobotData data;
};
struct RobotCommand {
  std::uint32_t cmd_flags{0};
  float jnt_pos[kJoints]{}, cart_pos[kFrameDim]{}, add_jnt_trq[kJoints]{}, add_tcp_ft[kCartVec]{},
      jnt_stiffness[kJoints]{}, jnt_damping[kJoints]{}, cart_stiffness[kCartVec]{}, cart_damping[kCartVec]{};
};
struct CmdData {
  Header head;
  KrlData krl;
  RobotCommand cmd;
};

enum class Parse : std::uint8_t { kOk, kWrongSize, kWrongId, kSizeFieldMismatch, kBadEnum, kNotFinite };
inline constexpr int kParseResults = 6;
const char* to_string(Parse p);

Parse decode(const std::uint8_t* bytes, std::size_t n, MsrData& out);
Parse decode(const std::uint8_t* bytes, std::size_t n, CmdData& out);
void encode(const MsrData& m, std::uint8_t (&out)[kMsrSize]);
void encode(const CmdData& c, std::uint8_t (&out)[kCmdSize]);

/// sendSeqCount ordering with 16-bit wrap: true when `seq` comes after `last`.
inline bool newer(std::uint16_t seq, std::uint16_t last) { return static_cast<std::int16_t>(seq - last) > 0; }

}  // namespace duet::dev::fri
