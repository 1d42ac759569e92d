#pragma once
// The message of the exception of type E a call throws, so that a test can look for the names and
// values it must hold; a test failure if the call throws nothing.
#include <gtest/gtest.h>

#include <string>

namespace neuroshard::test_support {

template <class E, class Call>
std::string message_of(Call&& call) {
  try {
    call();
  } catch (const E& error) {
    return error.what();
  }
  ADD_FAILURE() << "no exception was thrown";
  return {};
}

}  // namespace neuroshard::test_support
