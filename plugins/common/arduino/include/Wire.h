// The Arduino core's <Wire.h> for sketches built on the host: fake_arduino.h, included before
// the sketch, already declares Wire.
#pragma once
