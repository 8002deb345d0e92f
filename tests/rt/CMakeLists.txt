# tests for rt
