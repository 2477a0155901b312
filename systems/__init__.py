"""Drake LeafSystems of smclab: controllers, actuators, references, disturbances, ZMP."""
