// pneunet_rig: firmware of the PneuNet rig's Arduino Mega 2560, the board side of
// pneunet/RigDriver. ../../PROTOCOL.md is the specification; this sketch and rig_protocol.cpp
// implement it and must agree byte for byte (frame layout, checksum, line limit, field ranges).
// build-firmware: mega/atmega2560
//
// What it does, every pass of loop():
//   - reads the flex sensor every SAMPLE_PERIOD_MS and sends  $S,<seq>,<board_ms>,<adc>,<duty>*HH
//   - takes duty commands                                      $D,<seq>,<duty_permille>*HH
//   - switches the valve's MOSFET with a software PWM of period T = 1/30 s (the study's valve;
//     analogWrite's 490 Hz is far too fast for it), the duty latched at the start of each period
//   - closes the valve when no valid command came for WATCHDOG_MS (the host died, the cable
//     went, the driver stopped) and reports duty 0 until commands return.
// After every reset it sends $H,<protocol>,<reset_cause>*HH first.
//
// Wiring: flex sensor from 5 V to A0, DIVIDER_OHMS from A0 to GND (the driver's divider_resistor);
// the MOSFET's gate on VALVE_PIN with a 10 kOhm pull-down, so that the valve stays closed while
// the board resets or is being flashed.
//
// Build: scripts/build-firmware.sh, or the Arduino IDE / arduino-cli with board "Arduino Mega or
// Mega 2560"; no libraries.

const unsigned long SERIAL_BAUD = 115200;    // the driver's baud parameter
const uint8_t SENSOR_PIN = A0;
const uint8_t VALVE_PIN = 9;
const unsigned long SAMPLE_PERIOD_MS = 10;   // 100 readings per second
const unsigned long PWM_PERIOD_US = 33333;   // T = 1/30 s
const unsigned long WATCHDOG_MS = 500;       // longer than the driver's stale_deadline
const uint8_t MAX_LINE = 64;                 // from '$' to the last checksum digit
const unsigned long DUTY_FULL_SCALE = 1000;  // permille
const unsigned long PROTOCOL_VERSION = 1;

// Receiving: the line so far, from its '$'.
char line[MAX_LINE + 1];
uint8_t lineLength = 0;
bool inLine = false;

// The newest valid command, and when it came.
unsigned long commandedPermille = 0;
unsigned long lastCommandMs = 0;
bool commandSeen = false;

// The PWM period in progress.
unsigned long periodStartUs = 0;
unsigned long periodPermille = 0;

unsigned long readingSeq = 0;
unsigned long lastSampleMs = 0;

// The duty in force: the newest command's, or 0 once the watchdog fired.
unsigned long appliedPermille() {
  if (!commandSeen || millis() - lastCommandMs > WATCHDOG_MS) return 0;
  return commandedPermille;
}

// Sends "$<payload>*HH\n", HH the XOR of the payload's bytes in upper-case hex.
void sendFrame(const char* payload) {
  uint8_t sum = 0;
  for (const char* p = payload; *p != '\0'; ++p) sum ^= (uint8_t)*p;
  char tail[5];
  snprintf(tail, sizeof tail, "*%02X\n", sum);
  Serial.write('$');
  Serial.write(payload);
  Serial.write(tail);
}

int hexDigit(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  return -1;
}

// Reads a decimal field ending at ',' or `end` into `value`: 1 to 10 digits, at most `max`.
bool parseField(const char*& p, const char* end, unsigned long max, unsigned long& value) {
  const char* start = p;
  unsigned long long wide = 0;  // 64 bits, so that ten digits cannot overflow
  for (; p < end && *p != ','; ++p) {
    if (*p < '0' || *p > '9' || p - start >= 10) return false;
    wide = wide * 10 + (unsigned long long)(*p - '0');
  }
  if (p == start || wide > max) return false;
  value = (unsigned long)wide;
  return true;
}

// A complete line, without its '\n'. Anything but a valid $D command is ignored: the host
// counts what reaches the board from the readings' reported duty.
void handleLine() {
  if (lineLength > 0 && line[lineLength - 1] == '\r') --lineLength;
  const char* end = line + lineLength;
  const char* star = (const char*)memchr(line, '*', lineLength);
  if (star == NULL || end - star != 3) return;
  const int high = hexDigit(star[1]), low = hexDigit(star[2]);
  if (high < 0 || low < 0) return;
  uint8_t sum = 0;
  for (const char* p = line + 1; p < star; ++p) sum ^= (uint8_t)*p;
  if (sum != (uint8_t)(high * 16 + low)) return;
  if (star - line < 3 || line[1] != 'D' || line[2] != ',') return;
  const char* p = line + 3;
  unsigned long seq, duty;
  if (!parseField(p, star, 0xFFFFFFFFUL, seq) || p == star) return;
  ++p;  // the ','
  if (!parseField(p, star, DUTY_FULL_SCALE, duty) || p != star) return;
  commandedPermille = duty;
  lastCommandMs = millis();
  commandSeen = true;
}

// The host framer's rules: a '$' starts a line (cutting short any line in progress), '\n' ends
// it, a line longer than MAX_LINE is dropped and the rest of it ignored up to the next '$'.
void receive() {
  while (Serial.available() > 0) {
    const char c = (char)Serial.read();
    if (c == '$') {
      inLine = true;
      lineLength = 0;
      line[lineLength++] = c;
    } else if (!inLine) {
      // between lines: ignored
    } else if (c == '\n') {
      inLine = false;
      handleLine();
    } else if (lineLength < MAX_LINE || (c == '\r' && lineLength == MAX_LINE)) {
      line[lineLength++] = c;
    } else {
      inLine = false;
    }
  }
}

void driveValve() {
  const unsigned long now = micros();
  if (now - periodStartUs >= PWM_PERIOD_US) {
    periodStartUs += PWM_PERIOD_US;
    if (now - periodStartUs >= PWM_PERIOD_US) periodStartUs = now;  // a slow pass: start afresh
    periodPermille = appliedPermille();
  }
  const unsigned long onUs = periodPermille * PWM_PERIOD_US / DUTY_FULL_SCALE;
  // The watchdog closes the valve at once, not at the end of the period.
  const bool open = appliedPermille() > 0 && now - periodStartUs < onUs;
  digitalWrite(VALVE_PIN, open ? HIGH : LOW);
}

void sample() {
  const unsigned long now = millis();
  if (now - lastSampleMs < SAMPLE_PERIOD_MS) return;
  lastSampleMs += SAMPLE_PERIOD_MS;
  if (now - lastSampleMs >= SAMPLE_PERIOD_MS) lastSampleMs = now;
  const int adc = analogRead(SENSOR_PIN);
  char payload[48];
  snprintf(payload, sizeof payload, "S,%lu,%lu,%d,%lu", readingSeq++, now, adc,
           appliedPermille());
  sendFrame(payload);
}

void setup() {
  const uint8_t resetCause = MCUSR;  // 0 when the bootloader already cleared it
  MCUSR = 0;
  digitalWrite(VALVE_PIN, LOW);
  pinMode(VALVE_PIN, OUTPUT);
  Serial.begin(SERIAL_BAUD);
  char payload[24];
  snprintf(payload, sizeof payload, "H,%lu,%u", PROTOCOL_VERSION, (unsigned)resetCause);
  sendFrame(payload);
  periodStartUs = micros();
  lastSampleMs = millis();
}

void loop() {
  receive();
  driveValve();
  sample();
}
