#!/bin/sh
# Frames a broken or foreign peer might send. The driver must ignore and count
# the first seven (3 wrong lengths, 3 unknown motors, 1 remote frame); the
# kernel filter drops the last two before the driver sees them.
set -e
cansend vcan0 000#0102               # reply too short
cansend vcan0 000#                   # empty reply
cansend vcan0 002#0102               # 2-byte frame on motor 2's id
cansend vcan1 000#2A0102030405       # reply from motor 42: not configured
cansend vcan2 000#010203040506       # motor 1 lives on vcan0, not vcan2
cansend vcan3 009#0A0102030405       # id 9 claiming to be motor 10
cansend vcan0 001#R                  # remote frame on motor 1's id
cansend vcan3 123#0102030405060708   # foreign id: kernel-filtered
cansend vcan0 00000001#0102030405060708  # extended id: kernel-filtered
