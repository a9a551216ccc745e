#define BOOST_TEST_MODULE drumdem
#include <boost/test/unit_test.hpp>
