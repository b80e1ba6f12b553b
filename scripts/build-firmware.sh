#!/usr/bin/env bash
# Builds the Peltier board's firmware for the Arduino Uno (ATmega328P, 16 MHz) with Debian's
# gcc-avr/avr-libc: firmware/*.cpp plus the portable protocol and device core from
# cpp/src/peltier/. Writes build/firmware/peltier.{elf,hex}, prints the sizes and fails when the
# program does not fit the flash left by the Uno's bootloader or leaves too little RAM for the
# stack. Flash with: avrdude -p m328p -c arduino -P /dev/ttyACM0 -b 115200 -U flash:w:build/firmware/peltier.hex
set -euo pipefail
cd "$(dirname "$0")/.."

out=build/firmware
mkdir -p "$out"
for tool in avr-g++ avr-objcopy avr-size; do
  command -v "$tool" >/dev/null || { echo "build-firmware: $tool not found (apt-get install gcc-avr avr-libc binutils-avr)" >&2; exit 1; }
done

flash_total=32768
flash_bootloader=512        # optiboot on the Uno
ram_total=2048
stack_reserve=768           # kept free for the stack: the self-test measures about 615 B

# avr-g++ 5.4 defaults to gnu++98; gnu++11 is what the portable core is written for.
avr_flags=(-mmcu=atmega328p -DF_CPU=16000000UL -Os -std=gnu++11
  -Wall -Wextra -Werror -fno-exceptions -fno-rtti -fno-threadsafe-statics
  -ffunction-sections -fdata-sections -Wl,--gc-sections -Icpp/include -Ifirmware)
core=(cpp/src/peltier/protocol.cpp cpp/src/peltier/device_core.cpp)
avr-g++ "${avr_flags[@]}" firmware/main.cpp firmware/board.cpp firmware/uart.cpp firmware/smbus.cpp \
  "${core[@]}" -o "$out/peltier.elf"
avr-objcopy -O ihex -R .eeprom "$out/peltier.elf" "$out/peltier.hex"

avr-size "$out/peltier.elf"
read -r text data bss < <(avr-size "$out/peltier.elf" | awk 'NR == 2 {print $1, $2, $3}')
flash=$((text + data))
ram=$((data + bss))
flash_limit=$((flash_total - flash_bootloader))
ram_limit=$((ram_total - stack_reserve))
echo "firmware: flash ${flash} B of ${flash_limit} B (${flash_total} B less the bootloader)"
echo "firmware: static RAM ${ram} B (data ${data} + bss ${bss}) of ${ram_total} B; $((ram_total - ram)) B left for the stack (at least ${stack_reserve} B required)"
if [ "$flash" -gt "$flash_limit" ]; then
  echo "build-firmware: flash ${flash} B exceeds ${flash_limit} B" >&2
  exit 1
fi
if [ "$ram" -gt "$ram_limit" ]; then
  echo "build-firmware: static RAM ${ram} B exceeds ${ram_limit} B (leaves less than ${stack_reserve} B of stack)" >&2
  exit 1
fi

# The same core run on the simulated ATmega328P (simavr): codec check values and device rules
# with the AVR's 16-bit int, plus the stack high-water mark of the core's deepest paths.
command -v simavr >/dev/null || { echo "build-firmware: simavr not found (apt-get install simavr)" >&2; exit 1; }
avr-g++ "${avr_flags[@]}" firmware/selftest/selftest.cpp "${core[@]}" -o "$out/selftest.elf"
timeout 120 simavr -m atmega328p -f 16000000 "$out/selftest.elf" > "$out/selftest.log" 2>&1 || true
# simavr colours the UART lines and shows the newline as '.': keep the text only.
sed -e 's/\x1b\[[0-9;]*m//g' "$out/selftest.log" | grep -a '^selftest:' | sed -e 's/\.$//'
if ! grep -aq 'selftest: PASS' "$out/selftest.log"; then
  echo "build-firmware: the firmware self-test did not pass in simavr (see $out/selftest.log)" >&2
  exit 1
fi
