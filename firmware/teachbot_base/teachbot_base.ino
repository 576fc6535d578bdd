// teachbot_base: the wheeled base and sensors of the seed 001 robot on an Arduino UNO.
//
// Line protocol at 115200 baud, one ASCII command per line ('\n'), one reply line each
// (see src/teachbot/robot/hardware/base_link.py, which is the host side):
//   PING          -> OK PING teachbot_base 1
//   M <l> <r>     -> OK M <l> <r>        L298N PWM per side, -255..255 (clamped)
//   S             -> OK S                 both motors stop
//   R             -> OK R <cm> | ERR R no_echo    HC-SR04 range
//   L             -> OK L <0..1023>       light sensor (LDR divider on A0)
//   LED <0|1>     -> OK LED <0|1>         the lamp (LEDs through a transistor)
//   W <ms>        -> OK W <ms>            watchdog period, 100..5000 ms
//   anything else -> ERR <CMD> bad_command
// Watchdog: when no line arrives for the period, the motors stop (a crashed host or a
// pulled cable never leaves the robot driving). AUTO_LAMP switches the lamp from the
// light sensor with hysteresis when the host has not set it (seed 001 section IV.C).

// ---- wiring (docs/HARDWARE.md) ----
const int ENA = 5;    // L298N ENA (PWM), left side: both left motors in parallel
const int IN1 = 7;
const int IN2 = 8;
const int ENB = 6;    // L298N ENB (PWM), right side
const int IN3 = 9;
const int IN4 = 10;
const int TRIG = 11;  // HC-SR04
const int ECHO = 12;
const int LIGHT = A0; // LDR + 10k divider
const int LAMP = 13;  // LED lamp driver transistor (and the on-board LED)

const long BAUD = 115200;
const int VERSION = 1;
const int DARK_BELOW = 256;    // of 1023: lamp on
const int BRIGHT_ABOVE = 410;  // of 1023: lamp off

unsigned long watchdogMs = 500;
unsigned long lastLineMs = 0;
bool motorsOn = false;
bool hostSetLamp = false;
bool lampOn = false;
char line[40];
int lineLen = 0;

void side(int en, int a, int b, int pwm) {
  pwm = constrain(pwm, -255, 255);
  digitalWrite(a, pwm > 0 ? HIGH : LOW);
  digitalWrite(b, pwm < 0 ? HIGH : LOW);
  analogWrite(en, abs(pwm));
}

void motors(int left, int right) {
  side(ENA, IN1, IN2, left);
  side(ENB, IN3, IN4, right);
  motorsOn = (left != 0 || right != 0);
}

long rangeCm() {
  digitalWrite(TRIG, LOW);
  delayMicroseconds(2);
  digitalWrite(TRIG, HIGH);
  delayMicroseconds(10);
  digitalWrite(TRIG, LOW);
  unsigned long us = pulseIn(ECHO, HIGH, 25000UL);  // ~4 m and back
  if (us == 0) return -1;
  return (long)(us / 58UL);  // 343 m/s, there and back: 58 us per cm
}

void setLamp(bool on) {
  lampOn = on;
  digitalWrite(LAMP, on ? HIGH : LOW);
}

void handle(char *text) {
  char *cmd = strtok(text, " ");
  if (cmd == NULL) return;
  for (char *p = cmd; *p; ++p) *p = toupper(*p);
  char *a = strtok(NULL, " ");
  char *b = strtok(NULL, " ");
  if (strcmp(cmd, "PING") == 0) {
    Serial.print("OK PING teachbot_base "); Serial.println(VERSION);
  } else if (strcmp(cmd, "M") == 0 && a && b) {
    int l = constrain(atoi(a), -255, 255), r = constrain(atoi(b), -255, 255);
    motors(l, r);
    Serial.print("OK M "); Serial.print(l); Serial.print(' '); Serial.println(r);
  } else if (strcmp(cmd, "S") == 0) {
    motors(0, 0);
    Serial.println("OK S");
  } else if (strcmp(cmd, "R") == 0) {
    long cm = rangeCm();
    if (cm < 0) Serial.println("ERR R no_echo");
    else { Serial.print("OK R "); Serial.println(cm); }
  } else if (strcmp(cmd, "L") == 0) {
    Serial.print("OK L "); Serial.println(analogRead(LIGHT));
  } else if (strcmp(cmd, "LED") == 0 && a && (a[0] == '0' || a[0] == '1')) {
    hostSetLamp = true;
    setLamp(a[0] == '1');
    Serial.print("OK LED "); Serial.println(a[0]);
  } else if (strcmp(cmd, "W") == 0 && a) {
    watchdogMs = constrain(atol(a), 100L, 5000L);
    Serial.print("OK W "); Serial.println(watchdogMs);
  } else {
    Serial.print("ERR "); Serial.print(cmd); Serial.println(" bad_command");
  }
}

void setup() {
  int outs[] = {ENA, IN1, IN2, ENB, IN3, IN4, TRIG, LAMP};
  for (int i = 0; i < 8; ++i) pinMode(outs[i], OUTPUT);
  pinMode(ECHO, INPUT);
  motors(0, 0);
  Serial.begin(BAUD);
  Serial.println("# teachbot_base ready");  // the host skips lines that are not OK/ERR
  lastLineMs = millis();
}

void loop() {
  while (Serial.available() > 0) {
    char c = Serial.read();
    if (c == '\n' || c == '\r') {
      if (lineLen > 0) {
        line[lineLen] = '\0';
        lastLineMs = millis();
        handle(line);
        lineLen = 0;
      }
    } else if (lineLen < (int)sizeof(line) - 1) {
      line[lineLen++] = c;
    } else {
      lineLen = 0;  // an over-long line is noise: drop it
    }
  }
  if (motorsOn && millis() - lastLineMs > watchdogMs) motors(0, 0);  // the watchdog
  if (!hostSetLamp) {
    int level = analogRead(LIGHT);
    if (level < DARK_BELOW) setLamp(true);
    else if (level > BRIGHT_ABOVE) setLamp(false);
  }
}
