# dut_link
