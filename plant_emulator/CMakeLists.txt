# plant_emulator
