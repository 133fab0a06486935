// A window's picture as a PNG (offscreen_context.hpp write_window_png).
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkNew.h>
#include <vtkPNGWriter.h>
#include <vtkWindowToImageFilter.h>

#include <filesystem>

#include "ibdem/render/offscreen_context.hpp"
#include "ibdem/util/error.hpp"

namespace ibdem::render {

void write_window_png(vtkGenericOpenGLRenderWindow* window, const std::string& png, const std::string& what) {
  vtkNew<vtkWindowToImageFilter> grab;
  grab->SetInput(window);
  grab->SetInputBufferTypeToRGB();
  grab->ReadFrontBufferOff();
  grab->Update();
  vtkNew<vtkPNGWriter> writer;
  writer->SetFileName(png.c_str());
  writer->SetInputConnection(grab->GetOutputPort());
  writer->Write();
  if (writer->GetErrorCode() != 0 || !std::filesystem::is_regular_file(png))
    throw RunError(what + ": " + png + ": cannot write the PNG");
}

}  // namespace ibdem::render
