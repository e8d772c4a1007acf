# Timer ticks and UART RX interrupts through the PLIC: the firmware sleeps in WFI, counts ticks,
# echoes the received line in upper case and reports.
name: irq_demo
description: timer and UART RX interrupts, WFI between them
seed: 1
firmware: irq_demo
time_limit: 200ms
uart:
  baud: 115200
  rx_input: "hello irq\n"
  rx_start: 2ms
expect:
  - metric: uart.tx_text
    contains: "HELLO IRQ"
  - metric: uart.tx_text
    contains: "irq_demo done"
  - metric: clint.timer_interrupts
    above: 4
  - metric: cpu.wfi_time_s
    above: 1ms
  - metric: run.exit_code
    equals: 0
