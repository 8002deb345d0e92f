# tests for monitor
