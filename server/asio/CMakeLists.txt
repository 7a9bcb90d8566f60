# Asio and Beast in separate-compilation mode: their implementation is compiled once,
# here, instead of in every translation unit that uses them. Third-party code, so our
# warning set is not applied.
add_library(rotary_asio asio_impl.cpp)
add_library(rotary::asio ALIAS rotary_asio)
target_compile_definitions(rotary_asio PUBLIC
  BOOST_ASIO_SEPARATE_COMPILATION
  BOOST_BEAST_SEPARATE_COMPILATION
  BOOST_ASIO_NO_DEPRECATED)
target_compile_features(rotary_asio PUBLIC cxx_std_20)
target_link_libraries(rotary_asio PUBLIC Boost::headers Threads::Threads)
if(ROTARY_SANITIZE)
  target_compile_options(rotary_asio PRIVATE -fsanitize=address,undefined -fno-omit-frame-pointer)
  target_link_options(rotary_asio PUBLIC -fsanitize=address,undefined)
endif()
