// Linked with one layer's whole library and only the layers it declares (CMakeLists.txt): the
// link fails if the layer calls into one above it.
int main() {
  return 0;
}
