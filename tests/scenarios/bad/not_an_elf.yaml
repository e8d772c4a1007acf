name: not_an_elf
firmware: not_an_elf.elf
