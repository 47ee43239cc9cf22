// A shared object that opens fine but is not a qplan plugin: it exports
// something, just not qplan_plugin_descriptor().
extern "C" __attribute__((visibility("default"))) int qplan_not_a_descriptor() {
  return 42;
}
