// gaitcast::core from the installed package: load a gait model in-process: consumer_core MODEL
#include <model/model_io.hpp>
#include <cstdio>

int main(int, char** argv) {
  const gaitcast::GaitModel model = gaitcast::load_model(argv[1]);
  std::printf("core: model with %d latent modes\n", static_cast<int>(model.modes()));
  return model.modes() > 0 ? 0 : 1;
}
