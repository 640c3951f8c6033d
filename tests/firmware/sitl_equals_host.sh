#!/bin/sh
# The SITL image flown in the simulator's loop writes the same log, byte for byte, as the
# simulator's own flight computer: same code, same numbers, same exit code: log.ulg byte for byte
# (the info names no board: the host records what the simulator sees), and so each topic's CSV.
# usage: sitl_equals_host.sh GNCLAB SCENARIO OUT
gnclab=$1 scenario=$2 out=$3
mkdir -p "$out"
rm -rf "$out/host" "$out/sitl/log.ulg" "$out/sitl/csv"
"$gnclab" run "$scenario" -o "$out/host" > "$out/host.txt" 2>&1
host=$?
"$gnclab" firmware sitl "$scenario" -o "$out/sitl" > "$out/sitl.txt" 2>&1
sitl=$?
cat "$out/sitl.txt"
if [ "$host" -ne "$sitl" ]; then
  echo "exit codes differ: gnclab run $host, gnclab firmware sitl $sitl"
  cat "$out/host.txt"
  exit 1
fi
if [ "$host" -ne 0 ] && [ "$host" -ne 3 ]; then echo "the flights failed ($host)"; exit 1; fi
cmp "$out/host/log.ulg" "$out/sitl/log.ulg" || exit 1
for run in host sitl; do "$gnclab" log export "$out/$run" --csv -o "$out/$run/csv" > /dev/null || exit 1; done
diff -r "$out/host/csv" "$out/sitl/csv" || exit 1
echo "SITL log equals the simulator's: $(ls "$out/sitl/csv" | wc -l) topic files, $(wc -l < "$out/sitl/csv/log.csv") flight-tick lines"
