// hand_hub: firmware of the hand's sensor hub, an Arduino Mega 2560 reading the eleven BNO055 of
// the hand over six I2C buses and speaking HHP v1 to the host (../../PROTOCOL.md is the
// specification; this sketch and hub_protocol.cpp implement it and must agree byte for byte).
// build-firmware: mega/atmega2560
//
// Buses: two BNO055 a bus (COM3 low: 0x28, high: 0x29), sensor i (the layout's id) on bus i / 2:
//   bus 0: the Mega's hardware TWI (Wire, SDA 20, SCL 21) at 400 kHz: palm, thumb_base;
//   buses 1-5: bit-banged open-drain I2C on pins (22, 23), (24, 25), (26, 27), (28, 29), (30, 31)
//   (SDA, SCL), with external 4.7 kOhm pull-ups to 3.3 V, honouring the BNO055's clock stretching.
// Wire is the core's only I2C library and drives the one TWI; a TCA9548A mux would keep one bus
// but serialise it through the mux's switching too; separate buses keep a short bus per finger
// and a fault on one finger's wiring off the others.
// Timing: a sensor's read is 32 + 6 bytes in two transfers: about 1 ms on the TWI, about 4 ms
// bit-banged (digitalWrite speed). All eleven take about 40 ms a cycle: this board reaches about
// 25 Hz, not the 100 Hz fusion rate; an MCU with six hardware I2C controllers and DMA (research
// option B) runs the same protocol at 100 Hz. The cycle rate asked by SET_MODE is a ceiling.
//
// Build: scripts/build-firmware.sh, or the Arduino IDE with board "Arduino Mega or Mega 2560".

#include <Wire.h>

const unsigned long SERIAL_BAUD = 2000000;  // exact at 16 MHz with U2X
const uint16_t FIRMWARE_VERSION = 1;
const uint8_t MAGIC = 0xB5, PROTOCOL_VERSION = 0x10;
const uint8_t SENSORS = 11, BUSES = 6;
const uint8_t SOFT_SDA[BUSES] = {0, 22, 24, 26, 28, 30};
const uint8_t SOFT_SCL[BUSES] = {0, 23, 25, 27, 29, 31};

// BNO055 registers (datasheet 4.2), page 0 unless said.
const uint8_t CHIP_ID = 0x00, SW_REV_LSB = 0x04, PAGE_ID = 0x07, ACC_DATA = 0x08, TEMP = 0x34,
              SYS_ERR = 0x3A, OPR_MODE = 0x3D, SYS_TRIGGER = 0x3F, CALIB_START = 0x55,
              UNIQUE_ID = 0x50;  // page 1
const uint8_t MODE_CONFIG = 0x00, MODE_NDOF = 0x0C, BNO055_ID = 0xA0;

const uint8_t T_IMU = 0x01, T_STATUS = 0x02, T_SET_MODE = 0x10, T_GET_CALIB = 0x11,
              T_CALIB_BLOB = 0x12, T_SET_CALIB = 0x13, T_RESET = 0x16, T_SYNC = 0x17,
              T_ACK = 0x7F;
const uint8_t ST_PRESENT = 0x01, ST_BUS_ERROR = 0x02, ST_STALE = 0x04, ST_MAG_NEW = 0x08,
              ST_FUSION = 0x10;
const uint8_t ACK_OK = 0, ACK_BAD = 1, ACK_ABSENT = 2, ACK_BUS = 3, ACK_WRONG = 4;

struct Sensor {
  bool present;
  uint8_t chip_id, sys_err, st_result;
  uint16_t sw_rev;
  uint8_t uid[16];
  uint8_t last[32];  // ACC_DATA ... QUA_DATA as last read
};
Sensor sensors[SENSORS];
uint16_t bus_errors[BUSES], bus_nacks[BUSES];
uint16_t mask = 0x07FF, rate_hz = 100, cycle_us = 0;
uint8_t opr_mode = MODE_NDOF;
uint16_t tx_seq = 0;
uint32_t sample_counter = 0;
uint8_t reset_cause = 0;
uint64_t clock_us = 0;  // micros() unwrapped
uint32_t last_micros = 0;

uint64_t HubMicros() {
  const uint32_t now = micros();
  clock_us += (uint32_t)(now - last_micros);
  last_micros = now;
  return clock_us;
}

// ---- Bit-banged I2C (open drain: a line is driven low or released to its pull-up). ----
void Low(uint8_t pin) { pinMode(pin, OUTPUT); digitalWrite(pin, LOW); }
void Release(uint8_t pin) { pinMode(pin, INPUT); }
bool ReleaseScl(uint8_t bus) {
  Release(SOFT_SCL[bus]);
  // The BNO055 stretches the clock for up to about 500 us.
  for (uint16_t i = 0; i < 2000; ++i) {
    if (digitalRead(SOFT_SCL[bus])) return true;
    delayMicroseconds(1);
  }
  return false;
}
void SoftStart(uint8_t bus) {
  Release(SOFT_SDA[bus]);
  ReleaseScl(bus);
  Low(SOFT_SDA[bus]);
  Low(SOFT_SCL[bus]);
}
void SoftStop(uint8_t bus) {
  Low(SOFT_SDA[bus]);
  ReleaseScl(bus);
  Release(SOFT_SDA[bus]);
}
// Sends a byte; true when acknowledged.
bool SoftWrite(uint8_t bus, uint8_t byte) {
  for (uint8_t bit = 0; bit < 8; ++bit) {
    if (byte & 0x80) Release(SOFT_SDA[bus]); else Low(SOFT_SDA[bus]);
    byte <<= 1;
    if (!ReleaseScl(bus)) return false;
    Low(SOFT_SCL[bus]);
  }
  Release(SOFT_SDA[bus]);
  if (!ReleaseScl(bus)) return false;
  const bool ack = !digitalRead(SOFT_SDA[bus]);
  Low(SOFT_SCL[bus]);
  return ack;
}
uint8_t SoftRead(uint8_t bus, bool ack) {
  uint8_t byte = 0;
  Release(SOFT_SDA[bus]);
  for (uint8_t bit = 0; bit < 8; ++bit) {
    ReleaseScl(bus);
    byte = (byte << 1) | (digitalRead(SOFT_SDA[bus]) ? 1 : 0);
    Low(SOFT_SCL[bus]);
  }
  if (ack) Low(SOFT_SDA[bus]);
  ReleaseScl(bus);
  Low(SOFT_SCL[bus]);
  Release(SOFT_SDA[bus]);
  return byte;
}

// ---- Register access on either kind of bus; false on a NACK or a timeout (counted). ----
bool ReadRegs(uint8_t id, uint8_t reg, uint8_t* out, uint8_t len) {
  const uint8_t bus = id / 2, address = 0x28 + (id & 1);
  if (bus == 0) {
    Wire.beginTransmission(address);
    Wire.write(reg);
    if (Wire.endTransmission(false) != 0 || Wire.requestFrom(address, len) != len) {
      ++bus_nacks[bus];
      return false;
    }
    for (uint8_t i = 0; i < len; ++i) out[i] = Wire.read();
    return true;
  }
  SoftStart(bus);
  bool ok = SoftWrite(bus, address << 1) && SoftWrite(bus, reg);
  if (ok) {
    SoftStart(bus);  // repeated start
    ok = SoftWrite(bus, (address << 1) | 1);
  }
  if (ok) {
    for (uint8_t i = 0; i < len; ++i) out[i] = SoftRead(bus, i + 1 < len);
  }
  SoftStop(bus);
  if (!ok) ++bus_errors[bus];
  return ok;
}
bool WriteRegs(uint8_t id, uint8_t reg, const uint8_t* bytes, uint8_t len) {
  const uint8_t bus = id / 2, address = 0x28 + (id & 1);
  if (bus == 0) {
    Wire.beginTransmission(address);
    Wire.write(reg);
    for (uint8_t i = 0; i < len; ++i) Wire.write(bytes[i]);
    if (Wire.endTransmission() != 0) {
      ++bus_nacks[bus];
      return false;
    }
    return true;
  }
  SoftStart(bus);
  bool ok = SoftWrite(bus, address << 1) && SoftWrite(bus, reg);
  for (uint8_t i = 0; ok && i < len; ++i) ok = SoftWrite(bus, bytes[i]);
  SoftStop(bus);
  if (!ok) ++bus_errors[bus];
  return ok;
}
bool WriteReg(uint8_t id, uint8_t reg, uint8_t value) { return WriteRegs(id, reg, &value, 1); }

// Datasheet table 3-6: 19 ms into CONFIG, 7 ms out of it.
bool SetMode(uint8_t id, uint8_t mode) {
  if (!WriteReg(id, OPR_MODE, mode)) return false;
  delay(mode == MODE_CONFIG ? 19 : 7);
  return true;
}

void Probe(uint8_t id) {
  Sensor& s = sensors[id];
  uint8_t info[6];
  s.present = ReadRegs(id, CHIP_ID, &s.chip_id, 1) && s.chip_id == BNO055_ID;
  if (!s.present) return;
  if (ReadRegs(id, SW_REV_LSB, info, 2)) s.sw_rev = info[0] | (info[1] << 8);
  if (WriteReg(id, PAGE_ID, 1)) {
    ReadRegs(id, UNIQUE_ID, s.uid, 16);
    WriteReg(id, PAGE_ID, 0);
  }
  SetMode(id, opr_mode);
}

// ---- Frames: CRC-32C, and COBS straight onto Serial. ----
uint8_t frame[16 + 5 + 32 * SENSORS + 4];

uint32_t Crc32c(const uint8_t* bytes, uint16_t len) {
  uint32_t crc = 0xFFFFFFFFul;
  for (uint16_t i = 0; i < len; ++i) {
    crc ^= bytes[i];
    for (uint8_t bit = 0; bit < 8; ++bit) crc = (crc >> 1) ^ (0x82F63B78ul & (0ul - (crc & 1)));
  }
  return ~crc;
}
void Put16(uint8_t* at, uint16_t v) { at[0] = v & 0xFF; at[1] = v >> 8; }

// Writes the frame whose payload (`len` bytes) is at frame + 16.
void SendFrame(uint8_t type, uint16_t len, uint64_t hub_us) {
  frame[0] = MAGIC;
  frame[1] = PROTOCOL_VERSION;
  frame[2] = type;
  frame[3] = 0;
  Put16(frame + 4, tx_seq++);
  Put16(frame + 6, len);
  for (uint8_t i = 0; i < 8; ++i) frame[8 + i] = (uint8_t)(hub_us >> (8 * i));
  const uint32_t crc = Crc32c(frame, 16 + len);
  for (uint8_t i = 0; i < 4; ++i) frame[16 + len + i] = (uint8_t)(crc >> (8 * i));
  // COBS: each run of non-zero bytes (at most 254) after its length code.
  const uint16_t total = 16 + len + 4;
  uint16_t start = 0;
  while (true) {
    uint16_t end = start;
    while (end < total && frame[end] != 0 && end - start < 254) ++end;
    Serial.write((uint8_t)(end - start + 1));
    Serial.write(frame + start, end - start);
    if (end >= total) break;
    // A run of 254 ends without consuming a zero: the next run starts at it.
    const bool zero = frame[end] == 0 && end - start < 254;
    start = zero ? end + 1 : end;
    if (zero && start == total) {
      Serial.write((uint8_t)1);  // the trailing zero's empty run
      break;
    }
  }
  Serial.write((uint8_t)0);
}

void SendAck(uint8_t command, uint16_t seq, uint8_t status, const uint8_t* echo) {
  uint8_t* p = frame + 16;
  p[0] = command;
  Put16(p + 1, seq);
  p[3] = status;
  for (uint8_t i = 0; i < 8; ++i) p[4 + i] = echo ? echo[i] : 0;
  SendFrame(T_ACK, 12, HubMicros());
}

void Cycle() {
  const uint64_t frame_us = HubMicros();
  uint8_t* p = frame + 16;
  for (uint8_t i = 0; i < 4; ++i) p[i] = (uint8_t)(sample_counter >> (8 * i));
  ++sample_counter;
  uint8_t count = 0;
  uint8_t* entry = p + 5;
  for (uint8_t id = 0; id < SENSORS; ++id) {
    Sensor& s = sensors[id];
    if (!((mask >> id) & 1) || !s.present) continue;
    uint8_t data[32], tail[6];
    const int32_t read_at = (int32_t)(HubMicros() - frame_us);
    const bool ok = ReadRegs(id, ACC_DATA, data, 32) && ReadRegs(id, TEMP, tail, 6);
    uint8_t status = ST_PRESENT | (opr_mode >= 0x08 ? ST_FUSION : 0);
    if (!ok) {
      status |= ST_BUS_ERROR | ST_STALE;
      memcpy(data, s.last, 32);
      tail[1] = tail[5] = 0;
    } else {
      if (memcmp(data + 6, s.last + 6, 6) != 0) status |= ST_MAG_NEW;
      memcpy(s.last, data, 32);
    }
    entry[0] = id;
    entry[1] = status;
    entry[2] = tail[1];  // CALIB_STAT 0x35
    entry[3] = tail[5];  // SYS_STATUS 0x39
    // Registers: acc 0x08, mag 0x0E, gyr 0x14, (euler 0x1A), quat 0x20: the frame's order is acc,
    // gyr, mag, quat.
    memcpy(entry + 4, data, 6);
    memcpy(entry + 10, data + 12, 6);
    memcpy(entry + 16, data + 6, 6);
    if (status & ST_FUSION) memcpy(entry + 22, data + 24, 8); else memset(entry + 22, 0, 8);
    Put16(entry + 30, (uint16_t)(int16_t)read_at);
    entry += 32;
    ++count;
  }
  p[4] = count;
  cycle_us = (uint16_t)(HubMicros() - frame_us);
  SendFrame(T_IMU, 5 + 32 * count, frame_us);
}

void SendStatus() {
  uint8_t* p = frame + 16;
  Put16(p, FIRMWARE_VERSION);
  Put16(p + 2, cycle_us);
  p[4] = reset_cause;
  p[5] = BUSES;
  uint8_t* at = p + 6;
  for (uint8_t bus = 0; bus < BUSES; ++bus, at += 4) {
    Put16(at, bus_errors[bus]);
    Put16(at + 2, bus_nacks[bus]);
  }
  *at++ = SENSORS;
  for (uint8_t id = 0; id < SENSORS; ++id, at += 23) {
    const Sensor& s = sensors[id];
    at[0] = id;
    at[1] = s.present ? s.chip_id : 0;
    Put16(at + 2, s.sw_rev);
    at[4] = s.sys_err;
    at[5] = s.st_result;
    at[6] = id / 2;
    memcpy(at + 7, s.uid, 16);
  }
  SendFrame(T_STATUS, at - p, HubMicros());
}

// ---- Commands. ----
uint8_t rx[80];
uint8_t rx_len = 0;
bool rx_overflow = false;

void Handle(const uint8_t* f, uint8_t len) {
  if (len < 20 || f[0] != MAGIC || (f[1] >> 4) != 1) return;
  const uint16_t payload = f[6] | (f[7] << 8);
  if (16 + payload + 4 != len) return;
  uint32_t crc = 0;
  for (uint8_t i = 0; i < 4; ++i) crc |= (uint32_t)f[16 + payload + i] << (8 * i);
  if (crc != Crc32c(f, 16 + payload)) return;
  const uint8_t type = f[2];
  const uint16_t seq = f[4] | (f[5] << 8);
  const uint8_t* p = f + 16;
  uint8_t status = ACK_OK;
  const uint8_t id = p[0];
  if (type == T_SET_MODE && payload >= 5) {
    const uint16_t new_mask = p[0] | (p[1] << 8), new_rate = p[3] | (p[4] << 8);
    if (new_mask == 0 || (new_mask & ~0x07FF) || p[2] > 0x0C || new_rate == 0 || new_rate > 200) {
      status = ACK_BAD;
    } else {
      mask = new_mask;
      rate_hz = new_rate;
      opr_mode = p[2];
      for (uint8_t s = 0; s < SENSORS; ++s) {
        if (sensors[s].present && !(SetMode(s, MODE_CONFIG) && SetMode(s, opr_mode))) status = ACK_BUS;
      }
    }
  } else if ((type == T_GET_CALIB || type == T_SET_CALIB) && payload >= 1) {
    if (id >= SENSORS || (type == T_SET_CALIB && payload < 39)) {
      status = ACK_BAD;
    } else if (!sensors[id].present) {
      status = ACK_ABSENT;
    } else if (type == T_SET_CALIB && memcmp(p + 1, sensors[id].uid, 16) != 0) {
      status = ACK_WRONG;
    } else {
      uint8_t blob[22];
      bool ok = SetMode(id, MODE_CONFIG);
      if (type == T_GET_CALIB) {
        ok = ok && ReadRegs(id, CALIB_START, blob, 22);
      } else {
        memcpy(blob, p + 17, 22);
        ok = ok && WriteRegs(id, CALIB_START, blob, 22);
      }
      ok = SetMode(id, opr_mode) && ok;
      if (!ok) {
        status = ACK_BUS;
      } else if (type == T_GET_CALIB) {
        uint8_t* out = frame + 16;
        out[0] = id;
        memcpy(out + 1, sensors[id].uid, 16);
        memcpy(out + 17, blob, 22);
        SendFrame(T_CALIB_BLOB, 39, HubMicros());
      }
    }
  } else if (type == T_RESET && payload >= 2) {
    const uint16_t which = p[0] | (p[1] << 8);
    for (uint8_t s = 0; s < SENSORS; ++s) {
      if ((which >> s) & 1) WriteReg(s, SYS_TRIGGER, 0x20);
    }
    delay(650);  // datasheet table 1-2: power-on reset to normal mode
    for (uint8_t s = 0; s < SENSORS; ++s) {
      if ((which >> s) & 1) Probe(s);
    }
  } else if (type == T_SYNC && payload >= 8) {
    SendAck(type, seq, ACK_OK, p);
    return;
  } else {
    return;  // not a command this hub takes: no answer
  }
  SendAck(type, seq, status, nullptr);
}

void Receive() {
  while (Serial.available() > 0) {
    const uint8_t byte = Serial.read();
    if (byte != 0) {
      if (rx_len < sizeof rx) rx[rx_len++] = byte; else rx_overflow = true;
      continue;
    }
    // COBS decoding in place: the output never overtakes the input.
    uint8_t out = 0, at = 0;
    bool ok = !rx_overflow;
    while (ok && at < rx_len) {
      const uint8_t code = rx[at];
      if (code == 0 || at + code > rx_len) { ok = false; break; }
      for (uint8_t i = 1; i < code; ++i) rx[out++] = rx[at + i];
      at += code;
      if (code < 0xFF && at < rx_len) rx[out++] = 0;
    }
    if (ok && rx_len > 0) Handle(rx, out);
    rx_len = 0;
    rx_overflow = false;
  }
}

unsigned long next_cycle = 0, next_status = 0;

void setup() {
  reset_cause = MCUSR;
  MCUSR = 0;
  Serial.begin(SERIAL_BAUD);
  Wire.begin();
  Wire.setClock(400000);
  for (uint8_t bus = 1; bus < BUSES; ++bus) {
    Release(SOFT_SDA[bus]);
    Release(SOFT_SCL[bus]);
  }
  delay(650);  // the BNO055's power-on time
  for (uint8_t id = 0; id < SENSORS; ++id) Probe(id);
  SendStatus();
  next_cycle = next_status = micros();
}

void loop() {
  Receive();
  const unsigned long now = micros();
  if ((long)(now - next_cycle) >= 0) {
    next_cycle += 1000000ul / rate_hz;
    if ((long)(now - next_cycle) > 0) next_cycle = now;  // behind: as fast as the buses go
    Cycle();
  }
  if ((long)(now - next_status) >= 0) {
    next_status = now + 1000000ul;
    SendStatus();
  }
}
