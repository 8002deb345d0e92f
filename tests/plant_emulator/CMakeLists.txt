# tests for plant_emulator
