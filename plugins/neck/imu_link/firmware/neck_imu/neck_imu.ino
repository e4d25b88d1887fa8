// neck_imu: firmware of the soft neck's Arduino Mega 2560 (the board the paper's lab used, USB
// 2341:0042) with an MPU-9250 on I2C, the board side of neck/ImuLink. ../../PROTOCOL.md is the
// specification; this sketch and imu_protocol.cpp implement it and must agree byte for byte.
// build-firmware: mega/atmega2560 uno
//
// After a reset (opening the USB port resets the board) it starts in the paper's legacy mode:
//   - checks WHO_AM_I (0x71) and the AK8963's WIA (0x48), sets the MPU-9250 to 200 Hz output
//     (1 kHz internal, DLPF 41 Hz) and the AK8963 to 16-bit continuous 100 Hz, over Wire with the
//     registers written here (no library);
//   - runs the orientation filter on every sample, discards DISCARD_SAMPLES, averages the next
//     OFFSET_SAMPLES pitch and roll values recursively into offsets (paper eqs. 6-7), then prints
//     the banner "123\n";
//   - answers each byte 'i' with "i<inclination>,o<orientation>\n" (degrees, 2 decimals; paper
//     eqs. 8-15), ignores other bytes.
// A HELLO frame (0x00, then a COBS frame; PROTOCOL.md) switches it to binary: it answers with
// INFO and streams raw 9-axis SAMPLE frames at the requested rate; a LEGACY frame switches back.
//
// Wiring: MPU-9250 breakout VCC 3.3 V (or a 5 V breakout with its regulator), GND, SDA to pin 20,
// SCL to pin 21 (Uno: A4, A5), AD0 to GND (address 0x68).
//
// Build: scripts/build-firmware.sh, or the Arduino IDE / arduino-cli with board "Arduino Mega or
// Mega 2560"; only the core's Wire library.

#include <Wire.h>

const unsigned long SERIAL_BAUD = 115200;  // the driver's baud; the paper's host used 9600
const uint16_t FIRMWARE_VERSION = 1;
const uint8_t PROTOCOL_VERSION = 0x10;  // 1.0: major << 4 | minor

// ---- The sensor. ----
const uint8_t MPU_ADDRESS = 0x68;  // AD0 low
const uint8_t MAG_ADDRESS = 0x0C;  // the AK8963 behind the MPU-9250's bypass
const uint8_t SMPLRT_DIV = 0x19, CONFIG = 0x1A, GYRO_CONFIG = 0x1B, ACCEL_CONFIG = 0x1C,
              ACCEL_CONFIG2 = 0x1D, INT_PIN_CFG = 0x37, INT_ENABLE = 0x38, INT_STATUS = 0x3A,
              ACCEL_XOUT_H = 0x3B, PWR_MGMT_1 = 0x6B, WHO_AM_I = 0x75;
const uint8_t AK_WIA = 0x00, AK_ST1 = 0x02, AK_HXL = 0x03, AK_CNTL1 = 0x0A, AK_ASAX = 0x10;
const uint8_t MPU_ID = 0x71, MAG_ID = 0x48;
const uint8_t ACCEL_SCALE = 0;  // +-2 g (code 0..3: 2, 4, 8, 16 g)
const uint8_t GYRO_SCALE = 0;   // +-250 deg/s (code 0..3: 250, 500, 1000, 2000)
const uint8_t MAG_MODE = 0x16;  // 16-bit output, continuous measurement mode 2: 100 Hz
const uint16_t OUTPUT_RATE_HZ = 200;  // 1 kHz / (1 + SMPLRT_DIV 4)
const uint8_t MAG_RATE_HZ = 100;

// ---- Legacy mode: the lab's estimate. ----
const int DISCARD_SAMPLES = 500;  // while the filter converges
const int OFFSET_SAMPLES = 500;   // averaged into the pitch and roll offsets (paper: 500)
const float MAHONY_KP = 10.0f;    // the SparkFun library's 2 * 5
const float MAHONY_KI = 0.0f;
// The lab's sketch fed the filter zero gyro rates (an accelerometer + magnetometer corrector);
// true feeds the gyroscope, the filter the paper names.
const bool LEGACY_USE_GYRO = false;
// The lab passed the magnetometer as (my, mx, mz); the datasheet's axes make it (my, mx, -mz).
const float MAG_Z_SIGN = 1.0f;
// The paper's hard-iron offsets (sec. 5.2, milligauss as the library works), for its own chip:
// measure yours (a figure 8 for 15 s) before trusting the legacy orientation.
const float MAG_BIAS_MG[3] = {49.53f, 633.23f, 451.66f};

// ---- Binary mode. ----
const uint8_t TYPE_HELLO = 0x01, TYPE_INFO = 0x02, TYPE_SAMPLE = 0x03, TYPE_LEGACY = 0x04;
const uint8_t MAX_FRAME = 40;        // before COBS, header and CRC included
const uint8_t MAX_ENCODED = MAX_FRAME + 1;
const uint8_t STATUS_MAG_NEW = 0x01, STATUS_MAG_OVERFLOW = 0x02, STATUS_I2C_ERROR = 0x04,
              STATUS_LATE = 0x08;

uint8_t resetCause = 0;
uint8_t magAsa[3] = {128, 128, 128};
bool binaryMode = false;
uint8_t streamDivider = 0;  // send every Nth sample; 0: none
uint16_t txSeq = 0;

// The newest sample.
int16_t accel[3], gyro[3], mag[3];
uint8_t sampleStatus = 0;   // bits of the next SAMPLE, gathered since the last one sent
uint8_t samplesSinceSent = 0;
unsigned long lastSampleUs = 0;
unsigned long sampleUs = 0;

// The filter: the quaternion (scalar first) and its integral error.
float q[4] = {1.0f, 0.0f, 0.0f, 0.0f};
float eInt[3] = {0.0f, 0.0f, 0.0f};
float pitchOffset = 0.0f, rollOffset = 0.0f;  // rad

// Receiving: the frame so far.
uint8_t rx[MAX_ENCODED];
uint8_t rxLength = 0;
bool inFrame = false;
bool rxOverflow = false;

// ---- I2C. ----

bool writeRegister(uint8_t address, uint8_t reg, uint8_t value) {
  Wire.beginTransmission(address);
  Wire.write(reg);
  Wire.write(value);
  return Wire.endTransmission() == 0;
}

bool readRegisters(uint8_t address, uint8_t reg, uint8_t count, uint8_t* out) {
  Wire.beginTransmission(address);
  Wire.write(reg);
  if (Wire.endTransmission(false) != 0) return false;
  if (Wire.requestFrom(address, count) != count) return false;
  for (uint8_t i = 0; i < count; ++i) out[i] = (uint8_t)Wire.read();
  return true;
}

uint8_t readRegister(uint8_t address, uint8_t reg) {
  uint8_t value = 0;
  readRegisters(address, reg, 1, &value);
  return value;
}

// Sets both chips up; prints why not and returns false when one is missing or not itself.
bool initSensors() {
  const uint8_t mpu = readRegister(MPU_ADDRESS, WHO_AM_I);
  if (mpu != MPU_ID) {
    Serial.print("neck_imu: MPU-9250 WHO_AM_I is ");
    Serial.print((unsigned int)mpu);
    Serial.print(", expected 113 (0x71)\n");
    return false;
  }
  writeRegister(MPU_ADDRESS, PWR_MGMT_1, 0x00);  // wake
  delay(100);
  writeRegister(MPU_ADDRESS, PWR_MGMT_1, 0x01);  // clock from the gyroscope's PLL
  delay(200);
  writeRegister(MPU_ADDRESS, CONFIG, 0x03);       // gyro DLPF 41 Hz, 1 kHz internal
  writeRegister(MPU_ADDRESS, SMPLRT_DIV, 0x04);   // 200 Hz output
  writeRegister(MPU_ADDRESS, GYRO_CONFIG, GYRO_SCALE << 3);
  writeRegister(MPU_ADDRESS, ACCEL_CONFIG, ACCEL_SCALE << 3);
  writeRegister(MPU_ADDRESS, ACCEL_CONFIG2, 0x03);  // accel DLPF 41 Hz
  writeRegister(MPU_ADDRESS, INT_PIN_CFG, 0x22);    // latch data ready; I2C bypass to the AK8963
  writeRegister(MPU_ADDRESS, INT_ENABLE, 0x01);     // raw data ready
  delay(10);
  const uint8_t ak = readRegister(MAG_ADDRESS, AK_WIA);
  if (ak != MAG_ID) {
    Serial.print("neck_imu: AK8963 WIA is ");
    Serial.print((unsigned int)ak);
    Serial.print(", expected 72 (0x48)\n");
    return false;
  }
  writeRegister(MAG_ADDRESS, AK_CNTL1, 0x00);  // power down, then the fuse ROM
  delay(10);
  writeRegister(MAG_ADDRESS, AK_CNTL1, 0x0F);
  delay(10);
  readRegisters(MAG_ADDRESS, AK_ASAX, 3, magAsa);
  writeRegister(MAG_ADDRESS, AK_CNTL1, 0x00);
  delay(10);
  writeRegister(MAG_ADDRESS, AK_CNTL1, MAG_MODE);
  delay(10);
  return true;
}

// Reads the sample the MPU-9250 announces, and the magnetometer's when it has a new one; false
// while no new sample is ready.
bool readSample() {
  const uint8_t status = readRegister(MPU_ADDRESS, INT_STATUS);  // reading clears it
  if ((status & 0x01) == 0) return false;
  const unsigned long now = micros();
  if (lastSampleUs != 0 && now - lastSampleUs > 1500000UL / OUTPUT_RATE_HZ) {
    sampleStatus |= STATUS_LATE;
  }
  lastSampleUs = now;
  sampleUs = now;
  uint8_t raw[14];  // accel, temperature, gyro: big-endian
  if (!readRegisters(MPU_ADDRESS, ACCEL_XOUT_H, 14, raw)) {
    sampleStatus |= STATUS_I2C_ERROR;
    return true;
  }
  for (uint8_t axis = 0; axis < 3; ++axis) {
    accel[axis] = (int16_t)((raw[2 * axis] << 8) | raw[2 * axis + 1]);
    gyro[axis] = (int16_t)((raw[8 + 2 * axis] << 8) | raw[9 + 2 * axis]);
  }
  if ((readRegister(MAG_ADDRESS, AK_ST1) & 0x01) != 0) {
    uint8_t data[7];  // HXL..HZH little-endian, then ST2 (reading it ends the measurement)
    if (readRegisters(MAG_ADDRESS, AK_HXL, 7, data)) {
      for (uint8_t axis = 0; axis < 3; ++axis) {
        mag[axis] = (int16_t)((data[2 * axis + 1] << 8) | data[2 * axis]);
      }
      sampleStatus |= STATUS_MAG_NEW;
      if ((data[6] & 0x08) != 0) sampleStatus |= STATUS_MAG_OVERFLOW;
    } else {
      sampleStatus |= STATUS_I2C_ERROR;
    }
  }
  return true;
}

// ---- The legacy estimate. ----

// One Mahony update (Mahony, Hamel and Pflimlin 2008, with the magnetometer's reference
// flattened to the horizontal and vertical, as the SparkFun library does) with rates in rad/s.
void mahonyUpdate(float ax, float ay, float az, float gx, float gy, float gz, float mx, float my,
                  float mz, float dt) {
  float norm = sqrt(ax * ax + ay * ay + az * az);
  if (norm == 0.0f) return;
  ax /= norm;
  ay /= norm;
  az /= norm;
  norm = sqrt(mx * mx + my * my + mz * mz);
  if (norm == 0.0f) return;
  mx /= norm;
  my /= norm;
  mz /= norm;
  const float q0 = q[0], q1 = q[1], q2 = q[2], q3 = q[3];
  // The field in the earth frame, flattened to (bx, 0, bz).
  const float hx = 2.0f * (mx * (0.5f - q2 * q2 - q3 * q3) + my * (q1 * q2 - q0 * q3) +
                           mz * (q1 * q3 + q0 * q2));
  const float hy = 2.0f * (mx * (q1 * q2 + q0 * q3) + my * (0.5f - q1 * q1 - q3 * q3) +
                           mz * (q2 * q3 - q0 * q1));
  const float bx = sqrt(hx * hx + hy * hy);
  const float bz = 2.0f * (mx * (q1 * q3 - q0 * q2) + my * (q2 * q3 + q0 * q1) +
                           mz * (0.5f - q1 * q1 - q2 * q2));
  // Gravity and field as the estimate expects them in the sensor frame.
  const float vx = 2.0f * (q1 * q3 - q0 * q2), vy = 2.0f * (q0 * q1 + q2 * q3),
              vz = q0 * q0 - q1 * q1 - q2 * q2 + q3 * q3;
  const float wx = 2.0f * bx * (0.5f - q2 * q2 - q3 * q3) + 2.0f * bz * (q1 * q3 - q0 * q2);
  const float wy = 2.0f * bx * (q1 * q2 - q0 * q3) + 2.0f * bz * (q0 * q1 + q2 * q3);
  const float wz = 2.0f * bx * (q0 * q2 + q1 * q3) + 2.0f * bz * (0.5f - q1 * q1 - q2 * q2);
  const float ex = (ay * vz - az * vy) + (my * wz - mz * wy);
  const float ey = (az * vx - ax * vz) + (mz * wx - mx * wz);
  const float ez = (ax * vy - ay * vx) + (mx * wy - my * wx);
  if (MAHONY_KI > 0.0f) {
    eInt[0] += ex * dt;
    eInt[1] += ey * dt;
    eInt[2] += ez * dt;
  } else {
    eInt[0] = eInt[1] = eInt[2] = 0.0f;
  }
  gx += MAHONY_KP * ex + MAHONY_KI * eInt[0];
  gy += MAHONY_KP * ey + MAHONY_KI * eInt[1];
  gz += MAHONY_KP * ez + MAHONY_KI * eInt[2];
  // q' = q + dt/2 q (x) (0, g), every component from the old q.
  const float h = 0.5f * dt;
  q[0] = q0 + (-q1 * gx - q2 * gy - q3 * gz) * h;
  q[1] = q1 + (q0 * gx + q2 * gz - q3 * gy) * h;
  q[2] = q2 + (q0 * gy - q1 * gz + q3 * gx) * h;
  q[3] = q3 + (q0 * gz + q1 * gy - q2 * gx) * h;
  norm = sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  for (uint8_t i = 0; i < 4; ++i) q[i] /= norm;
}

// The newest sample into the filter, in the library's units: g, rad/s and milligauss with the
// lab's axis order.
void updateFilter(float dt) {
  const float aRes = (float)(2 << ACCEL_SCALE) / 32768.0f;
  const float gRes = (float)(250 << GYRO_SCALE) / 32768.0f * DEG_TO_RAD;
  const float mRes = 10.0f * 4912.0f / 32760.0f;  // mG per LSB, 16-bit
  float m[3];
  for (uint8_t axis = 0; axis < 3; ++axis) {
    const float adjust = ((float)magAsa[axis] - 128.0f) * 0.5f / 128.0f + 1.0f;
    m[axis] = (float)mag[axis] * mRes * adjust - MAG_BIAS_MG[axis];
  }
  const float g = LEGACY_USE_GYRO ? gRes : 0.0f;
  mahonyUpdate(accel[0] * aRes, accel[1] * aRes, accel[2] * aRes, gyro[0] * g, gyro[1] * g,
               gyro[2] * g, m[1], m[0], MAG_Z_SIGN * m[2], dt);
}

// Tait-Bryan pitch and roll of the estimate (the SparkFun example's), rad.
float pitchOf() { return -asin(2.0f * (q[1] * q[3] - q[0] * q[2])); }
float rollOf() {
  return atan2(2.0f * (q[0] * q[1] + q[2] * q[3]), q[0] * q[0] - q[1] * q[1] - q[2] * q[2] +
                                                       q[3] * q[3]);
}

// Paper eqs. 8-15 as the lab's calc_incl_orient: inclination is the angle between the
// platform's axis and the vertical, orientation the direction of the tilt, counter-clockwise,
// in [0, 360). At zero tilt the orientation is 0/0: 0 here.
void neckAngles(float& inclination, float& orientation) {
  const float theta = pitchOf() - pitchOffset;  // eq. 8
  const float phi = rollOf() - rollOffset;      // eq. 9
  const float x = sin(theta) * cos(phi), y = -sin(phi), z = cos(theta) * cos(phi);  // eq. 11
  float c = z / sqrt(x * x + y * y + z * z);  // eq. 13
  inclination = acos(c > 1.0f ? 1.0f : (c < -1.0f ? -1.0f : c)) * RAD_TO_DEG;
  const float horizontal = sqrt(x * x + y * y);
  if (horizontal == 0.0f) {
    orientation = 0.0f;
    return;
  }
  c = x / horizontal;  // eq. 15
  orientation = acos(c > 1.0f ? 1.0f : (c < -1.0f ? -1.0f : c)) * RAD_TO_DEG;
  if (phi < 0.0f) orientation = 360.0f - orientation;
  orientation = 360.0f - orientation;
  if (orientation >= 360.0f) orientation -= 360.0f;
}

void replyLegacy() {
  float inclination, orientation;
  neckAngles(inclination, orientation);
  Serial.print('i');
  Serial.print(inclination);
  Serial.print(",o");
  Serial.print(orientation);
  Serial.print('\n');
}

// ---- Binary frames. ----

uint16_t crc16(const uint8_t* data, uint8_t length) {
  uint16_t crc = 0xFFFF;
  for (uint8_t i = 0; i < length; ++i) {
    crc ^= (uint16_t)data[i] << 8;
    for (uint8_t bit = 0; bit < 8; ++bit) {
      crc = (crc & 0x8000) != 0 ? (uint16_t)((crc << 1) ^ 0x1021) : (uint16_t)(crc << 1);
    }
  }
  return crc;
}

void putU16(uint8_t* out, uint16_t value) {
  out[0] = (uint8_t)(value & 0xFF);
  out[1] = (uint8_t)(value >> 8);
}

// Sends header, `payload` and CRC, COBS-encoded, then the 0x00 delimiter.
void sendFrame(uint8_t type, const uint8_t* payload, uint8_t length, unsigned long deviceUs) {
  uint8_t raw[MAX_FRAME];
  raw[0] = PROTOCOL_VERSION;
  raw[1] = type;
  raw[2] = 0;  // flags
  putU16(raw + 3, txSeq++);
  putU16(raw + 5, (uint16_t)(deviceUs & 0xFFFF));
  putU16(raw + 7, (uint16_t)(deviceUs >> 16));
  for (uint8_t i = 0; i < length; ++i) raw[9 + i] = payload[i];
  const uint8_t size = 9 + length;
  putU16(raw + size, crc16(raw, size));
  uint8_t encoded[MAX_ENCODED + 1];
  uint8_t codeAt = 0, code = 1, out = 1;
  for (uint8_t i = 0; i < size + 2; ++i) {
    if (raw[i] == 0) {
      encoded[codeAt] = code;
      codeAt = out++;
      code = 1;
    } else {
      encoded[out++] = raw[i];
      ++code;
    }
  }
  encoded[codeAt] = code;
  encoded[out++] = 0;
  Serial.write(encoded, out);
}

void sendInfo() {
  uint8_t payload[13];
  putU16(payload, FIRMWARE_VERSION);
  payload[2] = readRegister(MPU_ADDRESS, WHO_AM_I);
  payload[3] = readRegister(MAG_ADDRESS, AK_WIA);
  payload[4] = magAsa[0];
  payload[5] = magAsa[1];
  payload[6] = magAsa[2];
  putU16(payload + 7, OUTPUT_RATE_HZ);
  payload[9] = MAG_RATE_HZ;
  putU16(payload + 10, streamDivider == 0 ? 0 : OUTPUT_RATE_HZ / streamDivider);
  payload[12] = resetCause;
  const uint8_t delimiter = 0;  // ends whatever legacy bytes went before
  Serial.write(&delimiter, 1);
  sendFrame(TYPE_INFO, payload, sizeof payload, micros());
}

void sendSample() {
  uint8_t payload[20];
  for (uint8_t axis = 0; axis < 3; ++axis) {
    putU16(payload + 2 * axis, (uint16_t)accel[axis]);
    putU16(payload + 6 + 2 * axis, (uint16_t)gyro[axis]);
    putU16(payload + 12 + 2 * axis, (uint16_t)mag[axis]);
  }
  payload[18] = ACCEL_SCALE | (GYRO_SCALE << 2) | 0x10;  // 0x10: 16-bit magnetometer
  payload[19] = sampleStatus;
  sampleStatus = 0;
  sendFrame(TYPE_SAMPLE, payload, sizeof payload, sampleUs);
}

// A complete frame (COBS-encoded, without its 0x00): anything but a valid HELLO or LEGACY is
// dropped, as PROTOCOL.md says.
void handleFrame() {
  uint8_t raw[MAX_FRAME];
  uint8_t size = 0, at = 0;
  while (at < rxLength) {
    const uint8_t code = rx[at];
    if (code == 0 || at + code > rxLength) return;
    for (uint8_t i = 1; i < code; ++i) {
      if (size >= MAX_FRAME) return;
      raw[size++] = rx[at + i];
    }
    at += code;
    if (code < 0xFF && at < rxLength) {
      if (size >= MAX_FRAME) return;
      raw[size++] = 0;
    }
  }
  if (size < 11) return;
  if (crc16(raw, size - 2) != (uint16_t)(raw[size - 2] | (raw[size - 1] << 8))) return;
  if ((raw[0] >> 4) != (PROTOCOL_VERSION >> 4)) return;
  if (raw[1] == TYPE_HELLO && size >= 13) {
    const uint16_t rate = (uint16_t)(raw[9] | (raw[10] << 8));
    binaryMode = true;
    txSeq = 0;
    if (rate == 0) {
      streamDivider = 0;
    } else {
      const uint16_t divider = (OUTPUT_RATE_HZ + rate / 2) / rate;
      streamDivider = divider < 1 ? 1 : (divider > 200 ? 200 : (uint8_t)divider);
    }
    samplesSinceSent = 0;
    sendInfo();
  } else if (raw[1] == TYPE_LEGACY) {
    binaryMode = false;
    streamDivider = 0;
  }
}

// The host receiver's rules (imu_protocol.h): outside a frame 0x00 is ignored, a byte of 1 to
// MAX_ENCODED starts a frame, 'i' asks for a legacy reply (legacy mode only), others are
// ignored; a frame runs to its 0x00.
void receive() {
  while (Serial.available() > 0) {
    const uint8_t c = (uint8_t)Serial.read();
    if (inFrame) {
      if (c == 0) {
        inFrame = false;
        if (!rxOverflow) handleFrame();
      } else if (rxLength < MAX_ENCODED) {
        rx[rxLength++] = c;
      } else {
        rxOverflow = true;
      }
    } else if (c >= 1 && c <= MAX_ENCODED) {
      inFrame = true;
      rxOverflow = false;
      rxLength = 0;
      rx[rxLength++] = c;
    } else if (c == 'i' && !binaryMode) {
      replyLegacy();
    }
  }
}

// ---- Start-up and the loop. ----

// Waits for the next sample and feeds it to the filter.
void nextSample() {
  const unsigned long before = sampleUs;
  while (!readSample()) {
  }
  updateFilter(before == 0 ? 1.0f / OUTPUT_RATE_HZ : (sampleUs - before) * 1e-6f);
}

void setup() {
  resetCause = MCUSR;  // 0 when the bootloader already cleared it
  MCUSR = 0;
  Serial.begin(SERIAL_BAUD);
  Wire.begin();
  Wire.setClock(400000);
  while (!initSensors()) delay(1000);
  for (int i = 0; i < DISCARD_SAMPLES; ++i) nextSample();
  // Eqs. 6-7: offset_i = offset_(i-1) (i - 1) / i + value_i / i.
  for (int i = 1; i <= OFFSET_SAMPLES; ++i) {
    nextSample();
    pitchOffset = pitchOffset * (i - 1) / i + pitchOf() / i;
    rollOffset = rollOffset * (i - 1) / i + rollOf() / i;
  }
  sampleStatus = 0;
  Serial.print("123\n");
}

void loop() {
  receive();
  const unsigned long before = sampleUs;
  if (!readSample()) return;
  updateFilter((sampleUs - before) * 1e-6f);
  if (binaryMode && streamDivider > 0 && ++samplesSinceSent >= streamDivider) {
    samplesSinceSent = 0;
    sendSample();
  }
}
