// The layering of core/ (docs/architecture.md): the includes in the sources, read as a graph between
// modules, form no cycle and stay inside the graph that core/CMakeLists.txt declares (which the build
// enforces through each library's include root); and core includes no Qt or VTK header.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;
using Graph = std::map<std::string, std::set<std::string>>;

struct IncludeSite {
  std::string file;  // core/<module>/<name>
  std::string header;
};

// module -> (included module -> where), from every core source file's #include "module/..." lines.
struct SourceGraph {
  Graph edges;
  std::map<std::pair<std::string, std::string>, IncludeSite> example;
  std::vector<IncludeSite> gui_includes;  // Qt or VTK
  std::set<std::string> modules;
};

SourceGraph readSourceGraph(const fs::path& core) {
  SourceGraph graph;
  for (const auto& entry : fs::directory_iterator(core))
    if (entry.is_directory()) graph.modules.insert(entry.path().filename().string());
  const std::regex quoted(R"(^\s*#\s*include\s*"([a-z_]+)/([^"]+)\")");
  const std::regex angled(R"(^\s*#\s*include\s*<((Q[A-Za-z]|vtk|QVTK)[^>]*)>)");
  for (const auto& module : graph.modules) {
    for (const auto& entry : fs::recursive_directory_iterator(core / module)) {
      if (!entry.is_regular_file()) continue;
      std::ifstream in(entry.path());
      std::string line;
      const std::string file = "core/" + module + "/" + entry.path().filename().string();
      while (std::getline(in, line)) {
        std::smatch match;
        if (std::regex_search(line, match, quoted)) {
          const std::string target = match[1];
          if (target == module || !graph.modules.count(target)) continue;
          graph.edges[module].insert(target);
          graph.example.try_emplace({module, target}, IncludeSite{file, match[1].str() + "/" + match[2].str()});
        } else if (std::regex_search(line, match, angled)) {
          graph.gui_includes.push_back({file, match[1]});
        }
      }
    }
  }
  return graph;
}

// "module:dep,dep" per line, as core/CMakeLists.txt writes it.
Graph readDeclaredGraph(const fs::path& file) {
  Graph graph;
  std::ifstream in(file);
  std::string line;
  while (std::getline(in, line)) {
    const auto colon = line.find(':');
    if (colon == std::string::npos) continue;
    auto& deps = graph[line.substr(0, colon)];
    std::stringstream rest(line.substr(colon + 1));
    std::string dep;
    while (std::getline(rest, dep, ','))
      if (!dep.empty()) deps.insert(dep);
  }
  return graph;
}

// A cycle as "a -> b -> a", or empty.
std::string findCycle(const Graph& graph) {
  std::map<std::string, int> state;  // 0 unvisited, 1 on the stack, 2 done
  std::vector<std::string> stack;
  std::string cycle;
  std::function<bool(const std::string&)> visit = [&](const std::string& node) {
    state[node] = 1;
    stack.push_back(node);
    const auto it = graph.find(node);
    if (it != graph.end()) {
      for (const auto& next : it->second) {
        if (state[next] == 1) {
          auto start = std::find(stack.begin(), stack.end(), next);
          for (; start != stack.end(); ++start) cycle += *start + " -> ";
          cycle += next;
          return true;
        }
        if (state[next] == 0 && visit(next)) return true;
      }
    }
    stack.pop_back();
    state[node] = 2;
    return false;
  };
  for (const auto& [node, _] : graph)
    if (state[node] == 0 && visit(node)) return cycle;
  return "";
}

std::set<std::string> reachable(const Graph& graph, const std::string& from) {
  std::set<std::string> seen;
  std::vector<std::string> todo{from};
  while (!todo.empty()) {
    const std::string node = todo.back();
    todo.pop_back();
    const auto it = graph.find(node);
    if (it == graph.end()) continue;
    for (const auto& next : it->second)
      if (seen.insert(next).second) todo.push_back(next);
  }
  return seen;
}

const fs::path kCore = fs::path(HOI_SOURCE_DIR) / "core";

TEST(ModuleGraph, CoreIncludesFormNoCycleAndStayInsideTheDeclaredLayers) {
  const SourceGraph sources = readSourceGraph(kCore);
  const Graph declared = readDeclaredGraph(HOI_MODULE_GRAPH_FILE);
  ASSERT_FALSE(declared.empty()) << "no declared graph in " << HOI_MODULE_GRAPH_FILE;
  EXPECT_EQ(findCycle(declared), "") << "core/CMakeLists.txt declares a cycle";
  EXPECT_EQ(findCycle(sources.edges), "") << "the includes of core/ form a cycle";
  for (const auto& module : sources.modules)
    EXPECT_TRUE(declared.count(module)) << "core/" << module << " is not a library in core/CMakeLists.txt";
  for (const auto& [module, targets] : sources.edges) {
    const auto allowed = reachable(declared, module);
    for (const auto& target : targets) {
      const auto& site = sources.example.at({module, target});
      EXPECT_TRUE(allowed.count(target)) << site.file << " includes " << site.header << ", but " << module
                                         << " does not depend on " << target << " in core/CMakeLists.txt";
    }
  }
}

TEST(ModuleGraph, CoreIncludesNoQtOrVtk) {
  const SourceGraph sources = readSourceGraph(kCore);
  for (const auto& site : sources.gui_includes)
    ADD_FAILURE() << site.file << " includes <" << site.header << ">: core is headless (no Qt, no VTK)";
}

TEST(ModuleGraph, TheCycleFinderFindsACycle) {
  EXPECT_EQ(findCycle({{"a", {"b"}}, {"b", {"c"}}, {"c", {"a"}}}), "a -> b -> c -> a");
  EXPECT_EQ(findCycle({{"a", {"b", "c"}}, {"b", {"c"}}}), "");
}

}  // namespace
