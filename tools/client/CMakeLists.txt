# The blocking HTTP client shared by rotaryctl, the integration tests and benchmarks.
rotary_library(client
  SOURCES http_client.cpp
  PUBLIC rotary::asio)
