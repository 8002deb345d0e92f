# tests for dut_link
