#include "viewer/overlay.hpp"

#include <algorithm>
#include <cstdio>
#include <stdexcept>

#include <imgui.h>
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_vulkan.h>

#include <strata/vk/vk_check.hpp>

namespace strata::viewer {
namespace {

// The backends' frame buffers rotate over this many draws; each draw's slot is reused two draws
// later, by which time the presenter has waited for the frame that used it (two frames in flight).
constexpr uint32_t kImageCount = 2;

// ImGui's backend reports its own calls' results here, without their text.
void check_imgui_vk(VkResult result) { vk::check(result, "a Vulkan call of ImGui's Vulkan backend"); }

vk::Owned<VkDescriptorPool> font_pool(VkDevice device) {
  VkDescriptorPoolSize size{VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 1};
  VkDescriptorPoolCreateInfo create{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
  create.flags = VK_DESCRIPTOR_POOL_CREATE_FREE_DESCRIPTOR_SET_BIT;
  create.maxSets = 1;
  create.poolSizeCount = 1;
  create.pPoolSizes = &size;
  VkDescriptorPool pool = VK_NULL_HANDLE;
  STRATA_VK(vkCreateDescriptorPool(device, &create, nullptr, &pool));
  return vk::Owned<VkDescriptorPool>(device, pool);
}

// Loads the copied frame and keeps it: the overlay blends over the volume. The image is in
// COLOR_ATTACHMENT_OPTIMAL throughout, so the pass has no layout transitions and needs no external
// dependencies: the presenter's barriers around it order it.
vk::Owned<VkRenderPass> overlay_pass(VkDevice device, VkFormat format) {
  VkAttachmentDescription colour{};
  colour.format = format;
  colour.samples = VK_SAMPLE_COUNT_1_BIT;
  colour.loadOp = VK_ATTACHMENT_LOAD_OP_LOAD;
  colour.storeOp = VK_ATTACHMENT_STORE_OP_STORE;
  colour.stencilLoadOp = VK_ATTACHMENT_LOAD_OP_DONT_CARE;
  colour.stencilStoreOp = VK_ATTACHMENT_STORE_OP_DONT_CARE;
  colour.initialLayout = colour.finalLayout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
  VkAttachmentReference reference{0, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL};
  VkSubpassDescription subpass{};
  subpass.pipelineBindPoint = VK_PIPELINE_BIND_POINT_GRAPHICS;
  subpass.colorAttachmentCount = 1;
  subpass.pColorAttachments = &reference;
  VkRenderPassCreateInfo create{VK_STRUCTURE_TYPE_RENDER_PASS_CREATE_INFO};
  create.attachmentCount = 1;
  create.pAttachments = &colour;
  create.subpassCount = 1;
  create.pSubpasses = &subpass;
  VkRenderPass pass = VK_NULL_HANDLE;
  STRATA_VK(vkCreateRenderPass(device, &create, nullptr, &pass));
  return vk::Owned<VkRenderPass>(device, pass);
}

vk::Owned<VkImageView> colour_view(VkDevice device, VkImage image, VkFormat format) {
  VkImageViewCreateInfo create{VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO};
  create.image = image;
  create.viewType = VK_IMAGE_VIEW_TYPE_2D;
  create.format = format;
  create.subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
  VkImageView view = VK_NULL_HANDLE;
  STRATA_VK(vkCreateImageView(device, &create, nullptr, &view));
  return vk::Owned<VkImageView>(device, view);
}

vk::Owned<VkFramebuffer> framebuffer(VkDevice device, VkRenderPass pass, VkImageView view, VkExtent2D extent) {
  VkFramebufferCreateInfo create{VK_STRUCTURE_TYPE_FRAMEBUFFER_CREATE_INFO};
  create.renderPass = pass;
  create.attachmentCount = 1;
  create.pAttachments = &view;
  create.width = extent.width;
  create.height = extent.height;
  create.layers = 1;
  VkFramebuffer handle = VK_NULL_HANDLE;
  STRATA_VK(vkCreateFramebuffer(device, &create, nullptr, &handle));
  return vk::Owned<VkFramebuffer>(device, handle);
}

}  // namespace

Overlay::Overlay(Window& window, const vk::Instance& instance, vk::Device& device, Presenter& presenter, bool shown)
    : device_(device), presenter_(presenter), shown_(shown) {
  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  ImGui::GetIO().IniFilename = nullptr;  // no imgui.ini left in the user's folder
  ImGui::StyleColorsDark();
  ImGui_ImplGlfw_InitForVulkan(window.handle(), true);  // chains the window's own callbacks
  pool_ = font_pool(device_.get());
  format_ = presenter.format().format;
  pass_ = overlay_pass(device_.get(), format_);
  ImGui_ImplVulkan_InitInfo info{};
  info.Instance = instance.get();
  info.PhysicalDevice = device_.physical();
  info.Device = device_.get();
  info.QueueFamily = device_.compute_family();
  info.Queue = device_.compute_queue();
  info.DescriptorPool = pool_.get();
  info.MinImageCount = kImageCount;
  info.ImageCount = kImageCount;
  info.MSAASamples = VK_SAMPLE_COUNT_1_BIT;
  info.CheckVkResultFn = check_imgui_vk;
  ImGui_ImplVulkan_Init(&info, pass_.get());
  upload_fonts();
  presenter_.set_overlay(this);
}

Overlay::~Overlay() {
  presenter_.set_overlay(nullptr);  // waits for the queue: nothing of ours is in use after it
  ImGui_ImplVulkan_Shutdown();
  ImGui_ImplGlfw_Shutdown();
  ImGui::DestroyContext();
}

// Once, before the first frame: the font atlas is copied into an image by a submission of its own.
void Overlay::upload_fonts() {
  vk::CommandBuffer commands = device_.allocate_command_buffer();
  commands.begin();
  ImGui_ImplVulkan_CreateFontsTexture(commands.get());
  commands.end();
  device_.wait(device_.submit(commands));
  ImGui_ImplVulkan_DestroyFontUploadObjects();
}

bool Overlay::wants_pointer() const { return shown_ && ImGui::GetIO().WantCaptureMouse; }

void Overlay::swapchain_made(const vk::Swapchain& swapchain) {
  if (swapchain.format().format != format_)
    throw std::runtime_error("view: the swapchain changed format; the overlay cannot follow");
  extent_ = swapchain.extent();
  for (VkImage image : swapchain.images()) {
    views_.push_back(colour_view(device_.get(), image, format_));
    framebuffers_.push_back(framebuffer(device_.get(), pass_.get(), views_.back().get(), extent_));
  }
}

void Overlay::swapchain_going() {
  framebuffers_.clear();
  views_.clear();
}

OverlayEdits Overlay::build(const OverlayStats& stats, WindowLevel wl, const ValueUnits& units, StereoKnobs stereo) {
  if (settle_ > 0) --settle_;
  ImGui_ImplVulkan_NewFrame();
  ImGui_ImplGlfw_NewFrame();
  ImGui::NewFrame();
  OverlayEdits edits;
  ImGui::SetNextWindowPos(ImVec2(8, 8), ImGuiCond_FirstUseEver);
  ImGui::SetNextWindowBgAlpha(0.6f);
  ImGui::Begin("strata", nullptr, ImGuiWindowFlags_AlwaysAutoResize);
  ImGui::PushItemWidth(120.0f);
  ImGui::Text("%.1f ms (%.1f fps)", stats.frame_ms, stats.frame_ms > 0.0 ? 1000.0 / stats.frame_ms : 0.0);
  ImGui::Text("%.3g samples/s", stats.samples_per_second);
  ImGui::Text("bricks: %d drawn, %d uploaded, of %d", stats.bricks_drawn, stats.bricks_uploaded, stats.bricks);
  ImGui::TextUnformatted(stats.view.c_str());
  ImGui::Separator();
  // Sliders in the volume's units, the window's width on a log scale (as the drag moves it).
  float width = float(units.width(wl.width)), level = float(units.value(wl.level));
  const float widest = float(units.width(16.0)), narrowest = float(units.width(1e-4));
  const char* format = units.file_values() ? "%.4g" : "%.4f";
  bool moved = ImGui::SliderFloat("window", &width, narrowest, widest, format, ImGuiSliderFlags_Logarithmic);
  moved |= ImGui::SliderFloat("level", &level, float(units.value(-1.0)), float(units.value(2.0)), format);
  if (moved) edits.window_level = WindowLevel{units.width_of(width), units.v_of(level)};
  ImGui::Text("%s (W resets)", units.describe(wl).c_str());
  if (stereo.shown) {
    ImGui::Separator();
    // The sliders' ranges are fixed by the first settings shown: a range that followed the value
    // would move under the pointer.
    if (stereo_scale_.convergence <= 0.0) stereo_scale_ = stereo;
    float separation = float(stereo.eye_separation), convergence = float(stereo.convergence);
    const float most = 4.0f * float(std::max(stereo_scale_.eye_separation, stereo_scale_.convergence / 30.0));
    bool changed = ImGui::SliderFloat("eye separation", &separation, 0.0f, most, "%.4g");
    changed |= ImGui::SliderFloat("convergence", &convergence, 0.05f * float(stereo_scale_.convergence),
                                  20.0f * float(stereo_scale_.convergence), "%.4g", ImGuiSliderFlags_Logarithmic);
    if (changed) edits.stereo = StereoKnobs{true, double(separation), double(convergence)};
  }
  ImGui::PopItemWidth();
  ImGui::End();
  ImGui::Render();
  return edits;
}

void Overlay::record(VkCommandBuffer commands, uint32_t index) {
  VkRenderPassBeginInfo begin{VK_STRUCTURE_TYPE_RENDER_PASS_BEGIN_INFO};
  begin.renderPass = pass_.get();
  begin.framebuffer = framebuffers_.at(index).get();
  begin.renderArea = {{0, 0}, extent_};
  vkCmdBeginRenderPass(commands, &begin, VK_SUBPASS_CONTENTS_INLINE);
  ImGui_ImplVulkan_RenderDrawData(ImGui::GetDrawData(), commands);
  vkCmdEndRenderPass(commands);
}

}  // namespace strata::viewer
