#define BOOST_TEST_MODULE drumdem
#include <boost/test/tree/traverse.hpp>
#include <boost/test/tree/visitor.hpp>
#include <boost/test/unit_test.hpp>

#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

namespace {

// `TEST -- --list-labels` prints "suite/case label label ..." for every case that carries a
// label decorator and exits: cmake/BoostTestDiscover.cmake gives those labels to the case's
// ctest test, next to the executable's own (Boost's --list_content does not show labels).
struct LabelLister : boost::unit_test::test_tree_visitor {
  std::vector<std::string> path;
  void visit(const boost::unit_test::test_case& tc) override {
    if (tc.p_labels->empty()) return;
    std::string name;
    for (const auto& suite : path) name += suite + "/";
    name += tc.p_name.get();
    for (const auto& label : tc.p_labels.get()) name += " " + label;
    std::printf("%s\n", name.c_str());
  }
  bool test_suite_start(const boost::unit_test::test_suite& ts) override {
    if (ts.p_parent_id != boost::unit_test::INV_TEST_UNIT_ID) path.push_back(ts.p_name);  // not the module
    return true;
  }
  void test_suite_finish(const boost::unit_test::test_suite& ts) override {
    if (ts.p_parent_id != boost::unit_test::INV_TEST_UNIT_ID) path.pop_back();
  }
};

struct ListLabelsOnRequest {
  ListLabelsOnRequest() {
    const auto& master = boost::unit_test::framework::master_test_suite();
    for (int k = 1; k < master.argc; ++k)
      if (std::string(master.argv[k]) == "--list-labels") {
        LabelLister lister;
        boost::unit_test::traverse_test_tree(master, lister, true);
        std::fflush(stdout);
        std::_Exit(0);
      }
  }
};

}  // namespace

BOOST_TEST_GLOBAL_CONFIGURATION(ListLabelsOnRequest);
