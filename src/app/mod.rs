pub struct GearwearApp;
