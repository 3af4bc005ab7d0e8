# tests for planners
