name: missing_firmware
time_limit: 1ms
