// Placeholder until the renderer lands.
namespace slosh::render {}
